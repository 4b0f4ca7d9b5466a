// Test support: states to put a coupling::HybridModel in, shared by the
// bridging tests (tests/core/bridging_domain_test.cc) and the tests of the
// hybrid on MPI ranks (tests/mpi/hybrid_ranks_test.cc). Only for tests.
#ifndef ldemfem_tests_hybrid_states_h
#define ldemfem_tests_hybrid_states_h

#include <ldemfem/coupling/hybrid_model.h>

#include <array>

namespace ldemfem_test
{
  /// The zero field (at rest, undisplaced).
  inline const ldemfem::coupling::HybridModel::VectorField zero
    = [](const std::array<double, 3> &) {
        return std::array<double, 3>{{0, 0, 0}};
      };

  /// Set @p model at rest in the uniform strain \f$\varepsilon_{yy}\f$ =
  /// @p e, u = (0, e y, 0), the upper grip at e @p height [m].
  inline void
  set_uniform_strain(ldemfem::coupling::HybridModel &model,
                     const double                    e,
                     const double                    height)
  {
    model.set_state(
      [e](const std::array<double, 3> &x) {
        return std::array<double, 3>{{0, e * x[1], 0}};
      },
      zero,
      e * height);
  }
} // namespace ldemfem_test

#endif
