# An out-of-tree component for hpsim: a pressure-relief valve with spool dynamics,
# built as a plugin the hpsim CLI loads, with its own tests.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<hpsim install prefix>
#   cmake --build build && ctest --test-dir build
#   hpsim run relief_circuit.yaml -o relief.csv      (loads build/librelief_valve.so)
cmake_minimum_required(VERSION 3.22)
project(relief_valve_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hpsim REQUIRED)
find_package(GTest REQUIRED)

# The plugin: one source file, loaded at run time.
add_library(relief_valve MODULE relief_valve.cpp)
target_link_libraries(relief_valve PRIVATE hpsim::hpsim)
target_compile_options(relief_valve PRIVATE -Wall -Wextra)
set_target_properties(relief_valve PROPERTIES PREFIX "lib")

# Its tests: the same source compiled into a test program.
enable_testing()
add_executable(relief_valve_tests relief_valve.cpp test_relief_valve.cpp)
target_link_libraries(relief_valve_tests PRIVATE hpsim::hpsim GTest::gtest GTest::gtest_main)
target_compile_options(relief_valve_tests PRIVATE -Wall -Wextra)
target_compile_definitions(relief_valve_tests PRIVATE
  EXAMPLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(relief_valve_tests)
