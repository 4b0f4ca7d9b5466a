// Test support: MPI initialised once for a GoogleTest executable that uses
// deal.II's distributed objects (include this header in one file of the
// executable). Only for tests.
#ifndef ldemfem_tests_mpi_environment_h
#define ldemfem_tests_mpi_environment_h

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <memory>

namespace ldemfem_test
{
  /// Calls MPI_Init (one thread) before the tests and MPI_Finalize after.
  class MpiEnvironment : public ::testing::Environment
  {
  public:
    void
    SetUp() override
    {
      int    argc = 0;
      char **argv = nullptr;
      mpi = std::make_unique<dealii::Utilities::MPI::MPI_InitFinalize>(argc,
                                                                       argv,
                                                                       1);
    }
    void
    TearDown() override
    {
      mpi.reset();
    }

  private:
    std::unique_ptr<dealii::Utilities::MPI::MPI_InitFinalize> mpi;
  };

  namespace
  {
    ::testing::Environment *const mpi_environment
      = ::testing::AddGlobalTestEnvironment(new MpiEnvironment);
  }
} // namespace ldemfem_test

#endif
