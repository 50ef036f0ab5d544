# A separate project that uses stickslip as a user would: find_package on the build tree (ctest
# test_consumer) or an install (test_consumer_install). Its program is the guide's C++ example.
cmake_minimum_required(VERSION 3.25)
project(stickslip_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(stickslip REQUIRED)
message(STATUS "stickslip found in ${stickslip_DIR}")
add_executable(example main.cpp)
target_link_libraries(example PRIVATE stickslip::stickslip)
target_compile_options(example PRIVATE -Wall -Wextra -Werror)
