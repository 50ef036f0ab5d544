# python/: the `stickslip` Python module (pybind11), built against Debian's /usr/bin/python3 (the
# interpreter first on PATH may be another one, without numpy). The package is laid out in
# ${PROJECT_BINARY_DIR}/python/stickslip: `PYTHONPATH=build/python /usr/bin/python3 -c "import stickslip"`.
set(pkg_dir ${PROJECT_BINARY_DIR}/python/stickslip)

# Scene files and the CLI's JSON come from cli/'s formatting sources (stickslip_cli_format, the
# program's own), so that to_dict() is the CLI's JSON by construction (until scene I/O moves into
# the library).
set(cli_dir ${PROJECT_SOURCE_DIR}/cli)
pybind11_add_module(stickslip_python MODULE NO_EXTRAS  # no LTO: it costs minutes of link on 2 cores
  module.cpp observer.cpp parameters.cpp structure.cpp simulate.cpp solve.cpp continuation.cpp atlas.cpp regions.cpp self_excited.cpp lyapunov.cpp load.cpp style.cpp basins.cpp)
target_include_directories(stickslip_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${cli_dir})
target_link_libraries(stickslip_python PRIVATE stickslip_cli_format)
target_compile_options(stickslip_python PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>>)
set_target_properties(stickslip_python PROPERTIES OUTPUT_NAME _stickslip LIBRARY_OUTPUT_DIRECTORY ${pkg_dir})
configure_file(stickslip/__init__.py ${pkg_dir}/__init__.py COPYONLY)
configure_file(stickslip/plot.py ${pkg_dir}/plot.py COPYONLY)
configure_file(stickslip/studies.py ${pkg_dir}/studies.py COPYONLY)

set(STICKSLIP_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages/stickslip
    CACHE STRING "Where `cmake --install` puts the Python package (relative to the prefix)")
install(TARGETS stickslip_python LIBRARY DESTINATION ${STICKSLIP_PYTHON_INSTALL_DIR})
install(FILES stickslip/__init__.py stickslip/plot.py stickslip/studies.py DESTINATION ${STICKSLIP_PYTHON_INSTALL_DIR})
# `stickslip study` runs the module's stickslip.studies with this interpreter: from the install's
# package when the program runs from its install (bin/ beside the prefix's STICKSLIP_PYTHON_INSTALL_DIR),
# else from the build tree's.
set_source_files_properties(${cli_dir}/study_command.cpp DIRECTORY ${cli_dir} PROPERTIES COMPILE_DEFINITIONS
  "STICKSLIP_PYTHON=\"${Python_EXECUTABLE}\";STICKSLIP_PYTHON_BUILD_DIR=\"${PROJECT_BINARY_DIR}/python\";STICKSLIP_PYTHON_INSTALL_DIR=\"${STICKSLIP_PYTHON_INSTALL_DIR}\";STICKSLIP_BINDIR=\"${CMAKE_INSTALL_BINDIR}\"")

# pytest (python3-pytest) with the same interpreter, one ctest test per file.
if(STICKSLIP_BUILD_TESTS)
  file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${py_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;STICKSLIP_BINARY=$<TARGET_FILE:stickslip_cli>;STICKSLIP_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples;STICKSLIP_REFERENCE_DIR=${PROJECT_SOURCE_DIR}/tests/reference")
  endforeach()
  # The example scripts (examples/python/), so that they cannot rot: Table 1 in full, the region
  # map in a small window; their pictures go into the build tree.
  set(example_dir ${PROJECT_SOURCE_DIR}/examples/python)
  set(example_out ${PROJECT_BINARY_DIR}/python/examples)
  add_test(NAME python_example_table1
    COMMAND ${Python_EXECUTABLE} ${example_dir}/table1.py --out ${example_out})
  add_test(NAME python_example_region_map
    COMMAND ${Python_EXECUTABLE} ${example_dir}/region_map.py --out ${example_out}/regions.png
            --xrange 0.6,1.2 --yrange 60,120 --lines 2 --columns 2 --check 10)
  # Figs. 13, 14 and 15(a) from files the program saved, in a small window (the guide's are the paper's).
  add_test(NAME python_example_paper_figures
    COMMAND sh -c "mkdir -p \"$2\" && \"$1\" atlas --from 3 --to 5 --json > \"$2/atlas.json\" && \"$1\" regions --y A0 --xrange 3,5 --yrange 80,90 --lines 1 --columns 0 --json > \"$2/regions.json\" && ${Python_EXECUTABLE} ${example_dir}/paper_figures.py --atlas \"$2/atlas.json\" --regions \"$2/regions.json\" --out \"$2\""
            sh $<TARGET_FILE:stickslip_cli> ${example_out}/paper_figures)
  # The guide's study figure: 50 small region maps on threads (a few seconds).
  add_test(NAME python_example_study_boundary
    COMMAND ${Python_EXECUTABLE} ${example_dir}/study_boundary.py --out ${example_out}/study-boundary.png
            --runs ${example_out}/study-boundary-runs)
  # `stickslip study` from an install runs the install's package (its provenance names it), not the build tree's.
  set(study_prefix ${PROJECT_BINARY_DIR}/python/study-prefix)
  add_test(NAME python_study_installed
    COMMAND sh -c "rm -rf \"$1\" && ${CMAKE_COMMAND} --install \"$2\" --prefix \"$1\" > /dev/null && env -u PYTHONPATH \"$1/bin/stickslip\" study \"$3\" --out \"$1/runs\" --quiet | grep -q \"(2 computed\" && grep -qF \"$1/$4\" \"$1/runs/study.csv.provenance.json\""
            sh ${study_prefix} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/tests/installed.study.toml ${STICKSLIP_PYTHON_INSTALL_DIR})
  set_tests_properties(python_example_table1 python_example_region_map python_example_paper_figures python_example_study_boundary PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLCONFIGDIR=${example_out}/matplotlib")
endif()
