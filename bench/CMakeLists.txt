# Benchmarks: hpsim against hand-coded SUNDIALS programs of the same equations.
# Executables go to <build>/bench/. See docs/benchmarks.md.

add_executable(bench_volume_chain volume_chain.cpp)
set_target_properties(bench_volume_chain PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
target_compile_options(bench_volume_chain PRIVATE ${HPSIM_WARNINGS})
# The hand-coded half talks to SUNDIALS directly, so it links the same modules
# hpsim_solvers uses privately.
target_link_libraries(bench_volume_chain PRIVATE
  hpsim fmt::fmt
  SUNDIALS::ida SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu
  SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
