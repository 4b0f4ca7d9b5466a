cmake_minimum_required(VERSION 3.18)
project(ldemfem VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# ---------------------------------------------------------------- deal.II --
find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT deal.II_FOUND)
  message(FATAL_ERROR
    "deal.II 9.4 was not found. On Debian run scripts/install-deps.sh "
    "(package libdeal.ii-dev), or pass -DDEAL_II_DIR=<path>.")
endif()
foreach(feature MPI TRILINOS P4EST HDF5)
  if(NOT DEAL_II_WITH_${feature})
    message(FATAL_ERROR
      "deal.II at ${DEAL_II_PATH} was built without ${feature}; ldemfem needs "
      "deal.II with MPI, Trilinos, p4est and HDF5 (Debian's libdeal.ii-dev).")
  endif()
endforeach()

# ------------------------------------------------------- other libraries --
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h)
if(NOT RANDOM123_INCLUDE_DIR)
  message(FATAL_ERROR "Random123 headers not found (Debian: librandom123-dev)")
endif()
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
if(NOT CLI11_INCLUDE_DIR)
  message(FATAL_ERROR "CLI11 headers not found (Debian: libcli11-dev)")
endif()

# ------------------------------------------------------------ the kernel --
# Everything that does not need deal.II: the lattice, the bar law, the random
# field, the time integrator, postprocessing and plain output. Compiles fast.
file(GLOB_RECURSE LDEMFEM_KERNEL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/lattice/*.cc
  ${CMAKE_SOURCE_DIR}/source/constitutive/*.cc
  ${CMAKE_SOURCE_DIR}/source/random/*.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/*.cc
  ${CMAKE_SOURCE_DIR}/source/loading/*.cc
  ${CMAKE_SOURCE_DIR}/source/postprocess/*.cc
  ${CMAKE_SOURCE_DIR}/source/output/*.cc)
add_library(ldemfem_kernel STATIC ${LDEMFEM_KERNEL_SOURCES})
target_include_directories(ldemfem_kernel PUBLIC
  ${CMAKE_SOURCE_DIR}/include ${RANDOM123_INCLUDE_DIR})
target_link_libraries(ldemfem_kernel PUBLIC
  MPI::MPI_CXX nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(ldemfem_kernel PRIVATE -Wall -Wextra)
# Threads in the lattice step (time_integration/step_schedule.cc and
# lattice_dynamics.cc); without OpenMP the kernel runs serially.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(ldemfem_kernel PRIVATE OpenMP::OpenMP_CXX)
endif()
# The lattice step: sqrt vectorises only without errno, and no fused
# multiply-add, so that its AVX-512, AVX2 and baseline loops (chosen at run
# time, step_kernels.cc) give the same bits; the files around them (the
# force loops, the schedule, the step, the bars' law, the platens) alike.
# Neither changes what the code computes.
set(LDEMFEM_STEP_SOURCES
  ${CMAKE_SOURCE_DIR}/source/time_integration/step_kernels.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/lattice_forces.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/step_schedule.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/lattice_dynamics.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/lattice_dynamics_figures.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/bar_states.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/dof_table.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/node_partition.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/rank_exchange.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/reference_step.cc
  ${CMAKE_SOURCE_DIR}/source/loading/tilting_platens.cc)
set_source_files_properties(${LDEMFEM_STEP_SOURCES}
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
# The row kernel also without trapping math: the bar law's division in its
# masked loop (StructuredRows::row_forces()) may then be computed for every
# bar and selected, so that the loop vectorises. No floating-point exception
# is ever tested, so this too changes nothing the code computes. (The rows'
# pattern, structured_rows.cc, with the same options.)
set_source_files_properties(
  ${CMAKE_SOURCE_DIR}/source/time_integration/structured_row_kernel.cc
  ${CMAKE_SOURCE_DIR}/source/time_integration/structured_rows.cc
  PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-ffp-contract=off;-fno-trapping-math")

# Checkpoints (source/output/checkpoint.cc): HDF5's C API, the parallel
# (Open MPI) flavour that deal.II links too, so that one process never holds
# two HDF5 libraries.
enable_language(C) # FindHDF5 compiles a C test
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(WARNING "HDF5 at ${HDF5_C_LIBRARIES} is serial; deal.II links the "
    "parallel one (Debian: libhdf5-openmpi-dev)")
endif()
message(STATUS "ldemfem checkpoints: HDF5 ${HDF5_VERSION} ${HDF5_C_LIBRARIES}")
target_include_directories(ldemfem_kernel SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(ldemfem_kernel PUBLIC ${HDF5_C_LIBRARIES})

# Plots (source/output/plots.cc): the scripts of this source tree, and the
# first python3 (of the PATH, then /usr/bin) that imports matplotlib and numpy.
set(LDEMFEM_PYTHON "" CACHE FILEPATH
  "Python interpreter for the plots; empty: found at configure time")
set(LDEMFEM_PLOT_PYTHON "${LDEMFEM_PYTHON}")
if(NOT LDEMFEM_PLOT_PYTHON)
  foreach(candidate IN ITEMS python3 /usr/bin/python3)
    execute_process(
      COMMAND ${candidate} -c "import sys, matplotlib, numpy; print(sys.executable)"
      RESULT_VARIABLE python_status OUTPUT_VARIABLE python_path
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(python_status EQUAL 0)
      set(LDEMFEM_PLOT_PYTHON "${python_path}")
      break()
    endif()
  endforeach()
endif()
if(LDEMFEM_PLOT_PYTHON)
  message(STATUS "ldemfem plots: ${LDEMFEM_PLOT_PYTHON}")
else()
  message(STATUS "ldemfem plots: no python3 with matplotlib and numpy (runs "
    "will say so and skip the PNG files)")
endif()
set_property(SOURCE ${CMAKE_SOURCE_DIR}/source/output/plots.cc APPEND PROPERTY
  COMPILE_DEFINITIONS
  LDEMFEM_SCRIPT_DIR="${CMAKE_SOURCE_DIR}/scripts"
  LDEMFEM_PYTHON="${LDEMFEM_PLOT_PYTHON}")

# ------------------------------------------- the deal.II side and the app --
# The parameters, the simulator and the models it steps (model/: the full
# lattice and the hybrid), the FE far field and the coupling.
file(GLOB_RECURSE LDEMFEM_DEALII_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/core/*.cc
  ${CMAKE_SOURCE_DIR}/source/model/*.cc
  ${CMAKE_SOURCE_DIR}/source/fe/*.cc
  ${CMAKE_SOURCE_DIR}/source/coupling/*.cc)
add_library(ldemfem_core STATIC ${LDEMFEM_DEALII_SOURCES})
target_include_directories(ldemfem_core PUBLIC ${CLI11_INCLUDE_DIR})
target_link_libraries(ldemfem_core ldemfem_kernel Eigen3::Eigen)
deal_ii_setup_target(ldemfem_core RELEASE)

add_executable(ldemfem ${CMAKE_SOURCE_DIR}/source/app/main.cc)
target_link_libraries(ldemfem ldemfem_core)
deal_ii_setup_target(ldemfem RELEASE)
set_target_properties(ldemfem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# ----------------------------------------------------------------- tests --
option(LDEMFEM_BUILD_TESTS "Build the test suite" ON)
if(LDEMFEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

option(LDEMFEM_BUILD_BENCHMARKS "Build the benchmarks" OFF)
if(LDEMFEM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
