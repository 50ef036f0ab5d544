# ctest's test_consumer and test_consumer_install: configure, build and run the consumer project
# against the build tree (PREFIX is the build directory) or against an install of it (INSTALL_FROM
# is the build directory, installed into PREFIX first). The example runs on RUN_FILE.
if(INSTALL_FROM)
  file(REMOVE_RECURSE ${PREFIX})
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${INSTALL_FROM} --prefix ${PREFIX} RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake --install ${INSTALL_FROM} --prefix ${PREFIX} failed")
  endif()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC} -B ${BIN} -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=Release
                        -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer project did not configure against ${PREFIX}")
endif()
# The package found is the one asked for (an install must not fall back on the build tree).
string(REGEX MATCH "stickslip found in [^\n]*" found "${out}")
message(STATUS "${found}")
if(INSTALL_FROM AND NOT found MATCHES "in ${PREFIX}/")
  message(FATAL_ERROR "the consumer found stickslip outside the install ${PREFIX}: ${found}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BIN} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer project did not build")
endif()
execute_process(COMMAND ${BIN}/example ${RUN_FILE} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the example exited with ${rc}")
endif()
