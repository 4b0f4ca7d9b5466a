// Test support: states to put a coupling::HybridModel in, and what its
// velocity correction did, shared by the bridging tests
// (tests/dealii/bridging_domain_test.cc) and the tests of the hybrid on MPI
// ranks (tests/mpi/hybrid_ranks_test.cc). Only for tests.
#ifndef ldemfem_tests_hybrid_states_h
#define ldemfem_tests_hybrid_states_h

#include <ldemfem/coupling/hybrid_model.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <deal.II/base/mpi.h>

#include <array>
#include <cmath>
#include <cstdio>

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

  /// What one HybridModel::correct_velocities() did (velocity_correction()).
  struct VelocityCorrection
  {
    /// Total momentum \f$\sum m v\f$ before and after [kg m/s].
    std::array<double, 3> before, after;
    /// \f$\sum |m v_i|\f$ over the lattice DOFs [kg m/s]: the scale of
    /// the momentum's round-off.
    double scale;
    /// Largest constraint residual before and after [m/s].
    double residual_before, residual_after;
    /// Kinetic energy removed [J] (correct_velocities()'s result).
    double removed;

    /// Print the figures, after @p label, on rank 0 of MPI_COMM_WORLD.
    void
    print(const char *label) const
    {
      if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
        return;
      std::printf("%s: momentum change (%.2e, %.2e, %.2e) of sum|m v| %.3e; "
                  "residual %.3e -> %.3e m/s; kinetic energy removed %.3e J\n",
                  label,
                  after[0] - before[0],
                  after[1] - before[1],
                  after[2] - before[2],
                  scale,
                  residual_before,
                  residual_after,
                  removed);
    }
  };

  /// Call @p model.correct_velocities() and return what it did; @p dyn is
  /// the model's lattice dynamics, its nodes shared among the ranks of
  /// @p comm (owned_nodes()).
  inline VelocityCorrection
  velocity_correction(ldemfem::coupling::HybridModel                   &model,
                      const ldemfem::time_integration::LatticeDynamics &dyn,
                      const MPI_Comm                                    comm)
  {
    VelocityCorrection c;
    c.before               = model.momentum();
    c.residual_before      = model.max_constraint_residual();
    const auto nodes       = dyn.owned_nodes();
    double     local_scale = 0;
    for (std::size_t i = 3 * nodes.first; i < 3 * nodes.second; ++i)
      local_scale += dyn.mass[i / 3] * std::abs(dyn.velocity[i]);
    c.scale          = dealii::Utilities::MPI::sum(local_scale, comm);
    c.removed        = model.correct_velocities();
    c.after          = model.momentum();
    c.residual_after = model.max_constraint_residual();
    return c;
  }
} // namespace ldemfem_test

#endif
