find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests of the kernel: no deal.II, fast to compile. One executable per
# file tests/unit/*_test.cc.
file(GLOB LDEMFEM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cc)
foreach(test_source ${LDEMFEM_UNIT_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE ldemfem_kernel Eigen3::Eigen GTest::gtest_main)
  target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${test_name} PRIVATE
    LDEMFEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endforeach()

# Tests that need deal.II (parameters, FE, coupling): tests/dealii/*_test.cc.
file(GLOB LDEMFEM_DEALII_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dealii/*_test.cc)
foreach(test_source ${LDEMFEM_DEALII_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} ldemfem_core Eigen3::Eigen GTest::gtest_main)
  target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  deal_ii_setup_target(${test_name} RELEASE)
  target_compile_definitions(${test_name} PRIVATE
    LDEMFEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dealii)
endforeach()

# Application runs: tests/runs/*.sh, each given the ldemfem binary and a
# scratch directory; a script prints what it compares and exits non-zero on
# failure.
file(GLOB LDEMFEM_RUN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runs/*.sh)
foreach(test_script ${LDEMFEM_RUN_TESTS})
  get_filename_component(test_name ${test_script} NAME_WE)
  add_test(NAME run.${test_name}
    COMMAND bash ${test_script} $<TARGET_FILE:ldemfem> ${CMAKE_CURRENT_BINARY_DIR}/run-${test_name}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(run.${test_name} PROPERTIES LABELS run TIMEOUT 600)
endforeach()

# Models shared among MPI ranks: tests/mpi/*_test.cc, each run by mpirun on
# 1, 2 and 3 ranks (more ranks than cores are allowed). The lattice step's
# tests link the kernel only; those of the hybrid (tests/mpi/hybrid_*_test.cc)
# need deal.II and link ldemfem_core.
file(GLOB LDEMFEM_MPI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*_test.cc)
foreach(test_source ${LDEMFEM_MPI_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  if(test_name MATCHES "^hybrid_")
    target_link_libraries(${test_name} ldemfem_core GTest::gtest)
    deal_ii_setup_target(${test_name} RELEASE)
  else()
    target_link_libraries(${test_name} PRIVATE ldemfem_kernel GTest::gtest)
  endif()
  target_include_directories(${test_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  foreach(n_ranks 1 2 3)
    add_test(NAME mpi.${test_name}.np${n_ranks}
      COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe
              ${MPIEXEC_NUMPROC_FLAG} ${n_ranks} $<TARGET_FILE:${test_name}>)
    # Up to 3 ranks x 2 threads on a 2-core machine: with OpenMP's default
    # (active) waiting each rank's threads spin for milliseconds at every
    # barrier while the other ranks need the cores, and the np3 runs take
    # minutes instead of seconds (seen with plain `ctest`). These tests check
    # results, not speed, so they always wait passively.
    set_tests_properties(mpi.${test_name}.np${n_ranks} PROPERTIES
      LABELS mpi TIMEOUT 300 PROCESSORS ${n_ranks}
      ENVIRONMENT OMP_WAIT_POLICY=passive)
  endforeach()
endforeach()

# The results guard (tests/regression/results_guard.py): a fixed list of quick
# cases (default, rotating grips, frictionless platens, a dog-bone, a hybrid,
# 2 MPI ranks, a restart) whose curve.csv and summary.json results must be
# byte for byte those recorded in tests/regression/reference/. A change meant
# to change results re-records them (the script's header says how).
add_test(NAME regression.results_guard
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/results_guard.py compare
          ${CMAKE_CURRENT_SOURCE_DIR}/regression/reference
          --ldemfem $<TARGET_FILE:ldemfem>
          --scratch ${CMAKE_CURRENT_BINARY_DIR}/results-guard
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(regression.results_guard PROPERTIES LABELS regression TIMEOUT 600
  ENVIRONMENT OMP_WAIT_POLICY=passive)
