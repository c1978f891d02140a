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
find_package(CLI11 CONFIG REQUIRED)
# `hpsim optimize`: NLopt's algorithms through its C++ header nlopt.hpp (Debian's
# libnlopt-cxx-dev, which brings libnlopt-dev and its CMake package NLopt::nlopt).
find_package(NLopt CONFIG REQUIRED)

set(HPSIM_WARNINGS -Wall -Wextra)

# The library, one shared library per layer (docs/architecture.md). Each links only the
# layers below it and is linked with --no-undefined, so code that reaches up or sideways
# fails to link; tests/check_layers.py checks the same rule on the includes.
include(GNUInstallDirs)
set(HPSIM_LIBRARIES)
function(hpsim_layer name)
  cmake_parse_arguments(LAYER "" "" "DIRECTORIES;RECURSE;LAYERS;PUBLIC;PRIVATE" ${ARGN})
  set(sources)
  foreach(directory ${LAYER_DIRECTORIES})
    file(GLOB found CONFIGURE_DEPENDS ${directory}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  foreach(directory ${LAYER_RECURSE})
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${directory}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  add_library(hpsim_${name} SHARED ${sources})
  set_target_properties(hpsim_${name} PROPERTIES EXPORT_NAME ${name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
                        INSTALL_RPATH "$ORIGIN")
  target_include_directories(hpsim_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hpsim>)
  target_compile_options(hpsim_${name} PRIVATE ${HPSIM_WARNINGS})
  # Not in a sanitized build: clang links the sanitizers' runtime into the executable
  # only, so a shared library's references to it stay undefined until then. The regular
  # build checks the layers.
  if(NOT HPSIM_SANITIZE)
    target_link_options(hpsim_${name} PRIVATE "LINKER:--no-undefined")
  endif()
  list(TRANSFORM LAYER_LAYERS PREPEND hpsim_)
  target_link_libraries(hpsim_${name} PUBLIC ${LAYER_LAYERS} ${LAYER_PUBLIC}
                                      PRIVATE ${LAYER_PRIVATE})
  set(HPSIM_LIBRARIES ${HPSIM_LIBRARIES} hpsim_${name} PARENT_SCOPE)
endfunction()

set(HPSIM_SUNDIALS SUNDIALS::ida SUNDIALS::kinsol SUNDIALS::nvecserial
    SUNDIALS::sunmatrixsparse SUNDIALS::sunmatrixdense SUNDIALS::sunlinsolklu
    SUNDIALS::sunlinsoldense)
hpsim_layer(core DIRECTORIES framework/core PUBLIC fmt::fmt Eigen3::Eigen
            PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
hpsim_layer(numerics DIRECTORIES framework/numerics LAYERS core)
hpsim_layer(netlist DIRECTORIES framework/netlist LAYERS core PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
# A build that is not installed finds its model library in the source tree.
target_compile_definitions(hpsim_netlist PRIVATE
  HPSIM_BUILD_MODEL_LIBRARY="${CMAKE_SOURCE_DIR}/models")
hpsim_layer(assembly DIRECTORIES framework/assembly LAYERS core)
hpsim_layer(io DIRECTORIES framework/io LAYERS core numerics PRIVATE yaml-cpp)
hpsim_layer(analysis DIRECTORIES framework/analysis LAYERS core io)
hpsim_layer(components RECURSE components LAYERS core numerics io)
hpsim_layer(solvers DIRECTORIES solvers LAYERS core numerics assembly PRIVATE ${HPSIM_SUNDIALS})
hpsim_layer(study DIRECTORIES study LAYERS core numerics netlist assembly io analysis solvers
            PRIVATE yaml-cpp NLopt::nlopt)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  # `mpirun -np N hpsim batch ...` spreads a study's cases over the ranks.
  target_link_libraries(hpsim_study PRIVATE MPI::MPI_CXX)
  target_compile_definitions(hpsim_study PRIVATE HPSIM_WITH_MPI)
endif()

# All of it: what the CLI, the tests and an out-of-tree project link. The components
# register themselves when their library loads, and nothing names one of their symbols,
# so the linker must keep every layer it is given.
add_library(hpsim INTERFACE)
set_target_properties(hpsim PROPERTIES EXPORT_NAME hpsim)
target_link_libraries(hpsim INTERFACE ${HPSIM_LIBRARIES})
target_link_options(hpsim INTERFACE "LINKER:--no-as-needed")
add_library(hpsim::hpsim ALIAS hpsim)

add_executable(hpsim_cli cli/main.cpp)
target_compile_definitions(hpsim_cli PRIVATE
  HPSIM_PLOT_SCRIPT_BUILD="${CMAKE_SOURCE_DIR}/tools/hpsim_plot.py")
set_target_properties(hpsim_cli PROPERTIES OUTPUT_NAME hpsim
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_compile_options(hpsim_cli PRIVATE ${HPSIM_WARNINGS})
target_link_libraries(hpsim_cli PRIVATE hpsim CLI11::CLI11)

# Installation: the library, its public headers, the CLI and a CMake package, so an
# out-of-tree project does find_package(hpsim) and links hpsim::hpsim.
include(CMakePackageConfigHelpers)
install(TARGETS ${HPSIM_LIBRARIES} hpsim EXPORT hpsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hpsim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES tools/hpsim_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/hpsim)
# The model library, which `subsystem:` paths resolve against (docs/netlist-format.md).
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hpsim/models)
install(DIRECTORY framework components study DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hpsim
        FILES_MATCHING PATTERN "*.hpp")
# The solvers' public headers only: the others are internal and include SUNDIALS.
install(FILES solvers/simulator.hpp solvers/static_equilibrium.hpp solvers/linearize.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hpsim/solvers)
install(EXPORT hpsimTargets NAMESPACE hpsim::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hpsim)
configure_package_config_file(cmake/hpsimConfig.cmake.in
  ${CMAKE_BINARY_DIR}/hpsimConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hpsim)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hpsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hpsimConfig.cmake ${CMAKE_BINARY_DIR}/hpsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hpsim)

# The Python package (docs/python.md), when pybind11 is there. Not in a sanitized build:
# Python is not built with the sanitizers, whose runtime would have to be preloaded.
if(NOT HPSIM_SANITIZE)
  if(EXISTS /usr/bin/python3 AND NOT Python_EXECUTABLE)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(pybind11_FOUND)
  option(HPSIM_PYTHON "Build the Python package (pybind11)" ON)
elseif(HPSIM_SANITIZE)
  set(HPSIM_PYTHON OFF)
  message(STATUS "hpsim: no Python package in a sanitized build")
else()
  set(HPSIM_PYTHON OFF)
  message(STATUS "hpsim: pybind11 not found (apt-get install pybind11-dev): no Python package")
endif()
if(HPSIM_PYTHON)
  # Where `cmake --install` puts the package, under the prefix: the folder Debian's python3
  # reads for that prefix (/usr/local/lib/python3.X/dist-packages by default).
  set(HPSIM_PYTHON_INSTALL_DIR
      "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
      CACHE STRING "Install folder of the Python package, relative to the prefix")
  add_subdirectory(python)
endif()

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
