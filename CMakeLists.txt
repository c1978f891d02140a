cmake_minimum_required(VERSION 3.22)
project(hpsim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HPSIM_BUILD_TESTS "Build the test suite" ON)
option(HPSIM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(HPSIM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HPSIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; implies HPSIM_SANITIZE)" OFF)

if(HPSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HPSIM_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(HPSIM_SANITIZE ON)
  # Coverage instrumentation everywhere; the fuzzer's main only in the fuzz targets.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(HPSIM_SANITIZE)
  # Undefined behaviour stops the program, so a test or a fuzz run cannot pass over it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(SUNDIALS REQUIRED CONFIG COMPONENTS ida kinsol nvecserial sunmatrixsparse
             sunmatrixdense sunlinsolklu sunlinsoldense)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 CONFIG QUIET)

set(HPSIM_WARNINGS -Wall -Wextra)

# The library: framework, solvers and the built-in components. Shared, so that
# components register themselves when it loads (and so plugins share its registry).
file(GLOB HPSIM_FRAMEWORK_SOURCES CONFIGURE_DEPENDS framework/*.cpp)
file(GLOB HPSIM_SOLVER_SOURCES CONFIGURE_DEPENDS solvers/*.cpp)
file(GLOB_RECURSE HPSIM_COMPONENT_SOURCES CONFIGURE_DEPENDS components/*.cpp)
add_library(hpsim_core SHARED ${HPSIM_FRAMEWORK_SOURCES} ${HPSIM_SOLVER_SOURCES}
                              ${HPSIM_COMPONENT_SOURCES})
include(GNUInstallDirs)
set_target_properties(hpsim_core PROPERTIES OUTPUT_NAME hpsim EXPORT_NAME hpsim
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_include_directories(hpsim_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hpsim>)
add_library(hpsim::hpsim ALIAS hpsim_core)
target_compile_options(hpsim_core PRIVATE ${HPSIM_WARNINGS})
target_link_libraries(hpsim_core
  PUBLIC fmt::fmt Eigen3::Eigen
  PRIVATE yaml-cpp ${CMAKE_DL_LIBS} SUNDIALS::ida SUNDIALS::kinsol SUNDIALS::nvecserial
          SUNDIALS::sunmatrixsparse SUNDIALS::sunmatrixdense SUNDIALS::sunlinsolklu
          SUNDIALS::sunlinsoldense)

find_package(MPI COMPONENTS CXX QUIET)
add_executable(hpsim_cli cli/main.cpp cli/batch.cpp)
if(MPI_CXX_FOUND)
  # `mpirun -np N hpsim batch ...` spreads a study's cases over the ranks.
  target_link_libraries(hpsim_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hpsim_cli PRIVATE HPSIM_WITH_MPI)
endif()
target_compile_definitions(hpsim_cli PRIVATE
  HPSIM_PLOT_SCRIPT_BUILD="${CMAKE_SOURCE_DIR}/tools/hpsim_plot.py")
set_target_properties(hpsim_cli PROPERTIES OUTPUT_NAME hpsim
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_compile_options(hpsim_cli PRIVATE ${HPSIM_WARNINGS})
target_link_libraries(hpsim_cli PRIVATE hpsim_core)
if(TARGET CLI11::CLI11)
  target_link_libraries(hpsim_cli PRIVATE CLI11::CLI11)
endif()

# Installation: the library, its public headers, the CLI and a CMake package, so an
# out-of-tree project does find_package(hpsim) and links hpsim::hpsim.
include(CMakePackageConfigHelpers)
install(TARGETS hpsim_core EXPORT hpsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hpsim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES tools/hpsim_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/hpsim)
install(DIRECTORY framework solvers components DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hpsim
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT hpsimTargets NAMESPACE hpsim::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hpsim)
configure_package_config_file(cmake/hpsimConfig.cmake.in
  ${CMAKE_BINARY_DIR}/hpsimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hpsim)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hpsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hpsimConfig.cmake ${CMAKE_BINARY_DIR}/hpsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hpsim)

if(HPSIM_BUILD_TESTS OR HPSIM_FUZZ)
  enable_testing()
endif()
if(HPSIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HPSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(HPSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
