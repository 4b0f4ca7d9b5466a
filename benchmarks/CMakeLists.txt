# Benchmarks of the lattice step (doc/performance.md): Google Benchmark
# binaries; benchmarks/run.sh runs them next to LAMMPS and prints the tables.
# Configure with -DLDEMFEM_BUILD_BENCHMARKS=ON.
find_package(benchmark REQUIRED)
find_package(OpenMP COMPONENTS CXX)

add_executable(ldemfem_step_benchmark step_benchmark.cc)
target_link_libraries(ldemfem_step_benchmark PRIVATE ldemfem_kernel
  benchmark::benchmark)
if(OpenMP_CXX_FOUND)
  target_link_libraries(ldemfem_step_benchmark PRIVATE OpenMP::OpenMP_CXX)
endif()
# As the kernel: no fused multiply-add, sqrt without errno (so it vectorises).
target_compile_options(ldemfem_step_benchmark PRIVATE -Wall -Wextra
  -ffp-contract=off -fno-math-errno)
set_target_properties(ldemfem_step_benchmark PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Strong scaling over MPI ranks (run with mpirun by benchmarks/run.sh).
add_executable(ldemfem_mpi_step_benchmark mpi_step_benchmark.cc)
target_link_libraries(ldemfem_mpi_step_benchmark PRIVATE ldemfem_kernel)
target_compile_options(ldemfem_mpi_step_benchmark PRIVATE -Wall -Wextra)
set_target_properties(ldemfem_mpi_step_benchmark PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
