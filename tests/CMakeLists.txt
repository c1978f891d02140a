find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB HPSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hpsim_tests ${HPSIM_TEST_SOURCES})
target_compile_options(hpsim_tests PRIVATE ${HPSIM_WARNINGS})
# Test plugins: one good, and one for each way a plugin can be rejected.
foreach(plugin gain duplicate unmarked wrong_abi throwing)
  add_library(hpsim_test_${plugin}_plugin MODULE plugins/${plugin}_plugin.cpp)
  target_link_libraries(hpsim_test_${plugin}_plugin PRIVATE hpsim_core)
  target_compile_options(hpsim_test_${plugin}_plugin PRIVATE ${HPSIM_WARNINGS})
  add_dependencies(hpsim_tests hpsim_test_${plugin}_plugin)
endforeach()

target_include_directories(hpsim_tests PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(hpsim_tests PRIVATE
  HPSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HPSIM_CLI_PATH="$<TARGET_FILE:hpsim_cli>"
  HPSIM_GAIN_PLUGIN="$<TARGET_FILE:hpsim_test_gain_plugin>"
  HPSIM_THROWING_PLUGIN="$<TARGET_FILE:hpsim_test_throwing_plugin>"
  HPSIM_DUPLICATE_PLUGIN="$<TARGET_FILE:hpsim_test_duplicate_plugin>"
  HPSIM_UNMARKED_PLUGIN="$<TARGET_FILE:hpsim_test_unmarked_plugin>"
  HPSIM_WRONG_ABI_PLUGIN="$<TARGET_FILE:hpsim_test_wrong_abi_plugin>")
target_link_libraries(hpsim_tests PRIVATE hpsim yaml-cpp SUNDIALS::nvecserial GTest::gtest
                                          GTest::gtest_main)
add_dependencies(hpsim_tests hpsim_cli)
gtest_discover_tests(hpsim_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60)

# The out-of-tree example built and run against an installed hpsim (a temporary prefix).
# Not in a sanitized build: the example is built without the sanitizers' runtime, which a
# sanitized libhpsim needs loaded first; the regular build runs it.
if(NOT HPSIM_SANITIZE)
  add_test(NAME ExampleCustomComponent.BuildsAndRunsAgainstTheInstalledHpsim
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/example_custom_component.sh
                   ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/examples/custom_component)
  set_tests_properties(ExampleCustomComponent.BuildsAndRunsAgainstTheInstalledHpsim
                       PROPERTIES TIMEOUT 600)
  # The installed model library and its search path.
  add_test(NAME ModelLibrary.InstalledSubsystemsResolveAlongTheSearchPath
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/model_library/test_installed_library.sh
                   ${CMAKE_BINARY_DIR})
endif()

# Batch studies end to end: summaries, determinism across -j, MPI and shards, failures,
# plots (the bash script prints "N passed, M failed").
add_test(NAME Batch.StudiesSummariesMpiShardsAndPlots
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch/test_batch.sh $<TARGET_FILE:hpsim_cli>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(Batch.StudiesSummariesMpiShardsAndPlots PROPERTIES TIMEOUT 600)
if(HPSIM_SANITIZE)
  # Open MPI's own allocations outlive MPI_Finalize; they are not hpsim's leaks.
  set_tests_properties(Batch.StudiesSummariesMpiShardsAndPlots PROPERTIES
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
# Outputs (links, FIFOs, devices, full disks), strict integer options, refused study files,
# damaged results and plugins under parallel workers, from the command line.
add_test(NAME Batch.RobustOutputsOptionsAndStudies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch/test_robust_outputs.sh $<TARGET_FILE:hpsim_cli>
                 ${CMAKE_SOURCE_DIR} $<TARGET_FILE:hpsim_test_gain_plugin>)
set_tests_properties(Batch.RobustOutputsOptionsAndStudies PROPERTIES TIMEOUT 600)
add_test(NAME Plot.EveryKindAndItsErrors
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_hpsim_plot.sh ${CMAKE_SOURCE_DIR}/tools/hpsim_plot.py)
# The layering rule of docs/architecture.md, on the includes and on the CMake targets, and
# the checker's own test: it must name each fault planted in a copy of the tree.
add_test(NAME Layers.EveryIncludePointsDownOrWithinItsLayer
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${CMAKE_SOURCE_DIR})
add_test(NAME Layers.TheCheckNamesEveryBackEdge
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_catches_back_edges.sh ${CMAKE_SOURCE_DIR})
# Every shell command of README.md and docs/*.md, run in a scratch folder against this
# build (the slow ones in the lighter form their `command-test` marks give). Not in a
# sanitized build, whose runs take ten times longer, nor without the benchmarks, which
# docs/benchmarks.md runs.
if(NOT HPSIM_SANITIZE AND HPSIM_BUILD_BENCHMARKS)
  add_test(NAME Docs.EveryDocumentedCommandRuns
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_documented_commands.py
                   ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(Docs.EveryDocumentedCommandRuns PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
endif()
# The progress line of `hpsim run`: on a pseudo-terminal only, cleared at the end.
add_test(NAME Progress.ARunShowsItsProgressOnATerminalOnly
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/progress/test_progress_line.py
                 $<TARGET_FILE:hpsim_cli> ${CMAKE_SOURCE_DIR})
# The progress line of `hpsim batch`: a bar on a pseudo-terminal, a line per case elsewhere.
add_test(NAME Progress.ABatchShowsItsProgressOnATerminalOnly
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/progress/test_batch_progress.py
                 $<TARGET_FILE:hpsim_cli> ${CMAKE_SOURCE_DIR})
# The Python package (docs/python.md) against the CLI, and its example in a light form.
if(HPSIM_PYTHON)
  set(HPSIM_PYTHON_TEST_ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
      "PYTHONDONTWRITEBYTECODE=1"
      "HPSIM_CLI=$<TARGET_FILE:hpsim_cli>"
      "HPSIM_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
      "HPSIM_GAIN_PLUGIN=$<TARGET_FILE:hpsim_test_gain_plugin>")
  add_test(NAME Python.PackageAgainstTheCli
           COMMAND /usr/bin/python3 -m pytest -q -s -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME Python.PrechargeSweepExampleRuns
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/examples/python/precharge_sweep.py
                   ${CMAKE_BINARY_DIR}/python_precharge_sweep.png)
  set_tests_properties(Python.PackageAgainstTheCli Python.PrechargeSweepExampleRuns PROPERTIES
                       ENVIRONMENT "${HPSIM_PYTHON_TEST_ENVIRONMENT};HPSIM_EXAMPLE_T_END=1 s"
                       TIMEOUT 300)
  add_test(NAME Python.InstalledPackageImportsAndRuns
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/test_installed_package.sh ${CMAKE_BINARY_DIR}
                   ${HPSIM_PYTHON_INSTALL_DIR})
  add_dependencies(hpsim_tests _hpsim)
endif()
# hpsim optimize end to end: closed-form optima, bit-identical --resume, -j and MPI ranks,
# failed evaluations, the output files, located errors, the convergence plot.
add_test(NAME Optimize.ClosedFormOptimaResumeErrorsAndOutputs
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/optimize/test_optimize.sh $<TARGET_FILE:hpsim_cli>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(Optimize.ClosedFormOptimaResumeErrorsAndOutputs PROPERTIES TIMEOUT 600)
if(HPSIM_SANITIZE)
  set_tests_properties(Optimize.ClosedFormOptimaResumeErrorsAndOutputs PROPERTIES
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
# The progress line of `hpsim optimize`: on a pseudo-terminal only, cleared at the end.
add_test(NAME Progress.AnOptimizationShowsItsProgressOnATerminalOnly
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/progress/test_optimize_progress.py
                 $<TARGET_FILE:hpsim_cli> ${CMAKE_SOURCE_DIR})
