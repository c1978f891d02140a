find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB HPSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hpsim_tests ${HPSIM_TEST_SOURCES})
target_compile_options(hpsim_tests PRIVATE ${HPSIM_WARNINGS})
target_compile_definitions(hpsim_tests PRIVATE
  HPSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HPSIM_CLI_PATH="$<TARGET_FILE:hpsim_cli>")
target_link_libraries(hpsim_tests PRIVATE hpsim_core yaml-cpp GTest::gtest GTest::gtest_main)
add_dependencies(hpsim_tests hpsim_cli)
gtest_discover_tests(hpsim_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)
