# docs-api: the API reference from the public headers (Doxygen, Debian package doxygen), written
# to build/docs-api/html (not checked in, not part of the default build):
#   cmake --build build --target docs-api
# The headers document themselves in plain // comments; the input filter reads a comment block
# before a declaration as its description (///) and one after a member as the member's (///<).
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  add_custom_target(docs-api COMMAND ${CMAKE_COMMAND} -E echo "docs-api needs doxygen (apt-get install doxygen)" COMMAND false)
  return()
endif()
set(DOXYGEN_PROJECT_NAME "stickslip")
set(DOXYGEN_PROJECT_BRIEF "${PROJECT_DESCRIPTION}")
set(DOXYGEN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/docs-api)
set(DOXYGEN_GENERATE_LATEX NO)
set(DOXYGEN_EXTRACT_ALL YES)
set(DOXYGEN_FULL_PATH_NAMES YES)
set(DOXYGEN_STRIP_FROM_PATH ${PROJECT_SOURCE_DIR})
set(DOXYGEN_STRIP_FROM_INC_PATH ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/structures ${PROJECT_SOURCE_DIR}/solvers ${PROJECT_SOURCE_DIR}/io)
set(DOXYGEN_FILE_PATTERNS *.hpp)
set(DOXYGEN_WARN_IF_UNDOCUMENTED NO)
set(DOXYGEN_QUIET YES)
set(DOXYGEN_INPUT_FILTER "sed -f ${CMAKE_CURRENT_LIST_DIR}/doxygen-filter.sed")
doxygen_add_docs(docs-api
  ${PROJECT_SOURCE_DIR}/lib/stickslip ${PROJECT_SOURCE_DIR}/structures/stickslip
  ${PROJECT_SOURCE_DIR}/solvers/stickslip ${PROJECT_SOURCE_DIR}/io/stickslip
  COMMENT "The API reference from the public headers into ${PROJECT_BINARY_DIR}/docs-api/html")
