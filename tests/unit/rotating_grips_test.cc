// Tests of the rotating grips (loading::apply_rotating_grips(),
// LatticeDynamics::add_tilting_platen(), doc/model.md §2c): rigid platens
// hinged at the middle of each face that tilt about z.
//
// Closed form: a strip of two materials side by side (E1 for x < b/2, E2 for
// x > b/2) between hinged rigid platens is, by beam theory (plane sections),
// pulled at its hinges with the strain eps(r) = (U + dtheta r) / H, r = x -
// b/2, and the platens turn until the moment about the hinges vanishes:
//   int E(r) (U + dtheta r) r dr = 0
//   => dtheta = -3 (E2 - E1) / (E1 + E2) U / b,
//   F_rotating / F_clamped = 1 - 3 (E2 - E1)^2 / (4 (E1 + E2)^2),
// 1 - 1/12 for E2 = 2 E1. The lattice's static solution with the platens as
// two more unknowns approaches it as the strip gets slender; the explicit
// dynamics settles on that static solution; a run into fracture keeps the
// energy balance with the platens' own kinetic energy and damping.
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/loading/displacement_history.h>
#include <ldemfem/loading/grips.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "static_lattice.h"

using namespace ldemfem;
using time_integration::DofKind;
using time_integration::LatticeDynamics;

namespace
{
  constexpr double E = 75e9, nu = 0.25, rho = 2700, L = 0.005;

  /// An elastic strip of n_x x n_y x 1 modules whose bars right of the
  /// middle are @p ratio times stiffer (bars on the middle line: the mean).
  struct Strip
  {
    Strip(const unsigned int n_x, const unsigned int n_y, const double ratio)
      : lattice({n_x, n_y, 1, L}, nu, rho, true)
      , dynamics(lattice,
                 E,
                 std::vector<double>(lattice.n_bars(), 1.0),
                 std::vector<double>(lattice.n_bars(), 2.0))
    {
      const double xc = 0.5 * n_x * L;
      for (std::size_t b = 0; b < lattice.n_bars(); ++b)
      {
        const double x
          = 0.5
            * (lattice.reference_position[3 * lattice.bar_nodes[2 * b]]
               + lattice.reference_position[3 * lattice.bar_nodes[2 * b + 1]]);
        const double s = std::abs(x - xc) < 1e-9 * L ? 0.5 * (1 + ratio)
                         : x > xc                    ? ratio
                                                     : 1.0;
        dynamics.bar_states().scale_stiffness(b, s);
      }
    }
    lattice::Lattice lattice;
    LatticeDynamics  dynamics;
  };

  struct StaticState
  {
    double reaction;     ///< bar forces on the lower grip, upwards [N]
    double lower, upper; ///< platen rotations [rad]
  };

  /// Static solution for the hinge displacement @p u: the free DOFs and,
  /// with @p rotating, the two platen rotations as unknowns (u = u_p + T q:
  /// a held node moves by theta (X - b/2) in y and -theta (Y - y_h) in x).
  StaticState
  static_state(const Strip              &s,
               const loading::GripNodes &grips,
               const double              u,
               const bool                rotating)
  {
    const lattice::Lattice           &lat = s.lattice;
    const Eigen::SparseMatrix<double> K
      = ldemfem_test::stiffness_matrix(lat,
                                       s.dynamics.bar_states().stiffness());
    const std::size_t n  = lat.n_dofs();
    const double      xc = 0.5 * lat.grid().n_x * L;
    std::vector<int>  index(n, -1);
    int               nq = 0;
    Eigen::VectorXd   up = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < n; ++i)
      if (s.dynamics.dof_kind(i) == DofKind::free)
        index[i] = nq++;
    const int q_lower = nq, q_upper = nq + 1;
    if (rotating)
      nq += 2;
    std::vector<Eigen::Triplet<double>> tt;
    for (std::size_t i = 0; i < n; ++i)
      if (index[i] >= 0)
        tt.emplace_back(i, index[i], 1.0);
    for (const std::uint32_t node : grips.upper)
      up[3 * node + 1] = u;
    const double H = lat.grid().n_y * L;
    if (rotating)
      for (int side = 0; side < 2; ++side)
        for (const std::uint32_t node : side == 0 ? grips.lower : grips.upper)
        {
          const double *X = lat.reference_position.data() + 3 * node;
          const int     q = side == 0 ? q_lower : q_upper;
          tt.emplace_back(3 * node + 1, q, X[0] - xc);
          tt.emplace_back(3 * node, q, -(X[1] - (side == 0 ? 0.0 : H)));
        }
    Eigen::SparseMatrix<double> T(n, nq);
    T.setFromTriplets(tt.begin(), tt.end());
    const Eigen::SparseMatrix<double> Kq  = T.transpose() * K * T;
    const Eigen::VectorXd             rhs = -(T.transpose() * (K * up));
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(Kq);
    const Eigen::VectorXd                              q    = solver.solve(rhs);
    const Eigen::VectorXd                              full = up + T * q;
    const Eigen::VectorXd                              f    = K * full;
    StaticState                                        st{0.0, 0.0, 0.0};
    for (const std::uint32_t node : grips.lower)
      st.reaction -= f[3 * node + 1];
    if (rotating)
    {
      st.lower = q[q_lower];
      st.upper = q[q_upper];
    }
    return st;
  }
} // namespace

TEST(RotatingGrips, DofKindsAndPlatens)
{
  Strip      s(6, 6, 1.0);
  const auto grips
    = loading::apply_rotating_grips(s.lattice, 0.0, true, s.dynamics);
  ASSERT_EQ(s.dynamics.n_platens(), 2u);
  for (const auto *face : {&grips.lower, &grips.upper})
    for (const std::uint32_t node : *face)
    {
      // y moves with the platen; x on the face itself does not (clamped).
      EXPECT_EQ(s.dynamics.dof_kind(3 * node), DofKind::fixed);
      EXPECT_EQ(s.dynamics.dof_kind(3 * node + 1), DofKind::driven);
      EXPECT_EQ(s.dynamics.dof_kind(3 * node + 2), DofKind::fixed);
    }
  // A platen needs inertia off its hinge.
  LatticeDynamics &d = s.dynamics;
  EXPECT_THROW(d.add_tilting_platen(
                 {s.lattice.corner_node(3, 3, 0)}, 3 * L, 3 * L, false, true),
               std::invalid_argument);
  EXPECT_THROW(d.set_platen_state({1.0}), std::invalid_argument);
}

TEST(RotatingGrips, StaticStripApproachesBeamTheory)
{
  // Slender strips: the end zones, where the platens' plane section meets
  // the plate, take a shrinking share of the height.
  const double u = 1e-6, ratio = 2.0;
  const double expected_ratio
    = 1 - 3 * (ratio - 1) * (ratio - 1) / (4 * (1 + ratio) * (1 + ratio));
  double previous_error = 1.0;
  for (const unsigned int slenderness : {2u, 4u, 8u})
  {
    const unsigned int nx = 8, ny = slenderness * nx;
    Strip              rot(nx, ny, ratio), fix(nx, ny, ratio);
    const auto         gr
      = loading::apply_rotating_grips(rot.lattice, 0.0, true, rot.dynamics);
    const auto gf
      = loading::apply_fixed_grips(fix.lattice, 0.0, true, fix.dynamics);
    const StaticState r      = static_state(rot, gr, u, true);
    const StaticState f      = static_state(fix, gf, u, false);
    const double      b      = nx * L;
    const double      dtheta = -3 * (ratio - 1) / (1 + ratio) * u / b;
    const double      error  = r.reaction / f.reaction - expected_ratio;
    std::cout << "H/b = " << slenderness
              << ": F_rot / F_fixed = " << r.reaction / f.reaction << " (beam "
              << expected_ratio
              << "), dtheta / beam = " << (r.upper - r.lower) / dtheta
              << ", theta_lower + theta_upper = " << r.lower + r.upper << "\n";
    // Top and bottom are mirror images: the platens turn opposite ways.
    EXPECT_NEAR(r.lower + r.upper, 0.0, 1e-9 * std::abs(dtheta));
    // Rotation frees the specimen: always softer than clamped.
    EXPECT_LT(r.reaction, f.reaction);
    // Converging on beam theory from the clamped side.
    EXPECT_GT(error, 0.0);
    EXPECT_LT(error, previous_error);
    previous_error = error;
    if (slenderness == 8)
    {
      EXPECT_NEAR(r.reaction / f.reaction, expected_ratio, 2e-3);
      EXPECT_NEAR((r.upper - r.lower) / dtheta, 1.0, 0.01);
    }
  }
}

TEST(RotatingGrips, DynamicsSettlesOnTheStaticSolution)
{
  // The face nodes only, and the first row of module centres too (held
  // half a module below the face: the platen moves them in x as well).
  for (const double held_depth : {0.0, 0.5 * L})
  {
    SCOPED_TRACE("held depth " + std::to_string(held_depth));
    const unsigned int nx = 6, ny = 12;
    Strip              s(nx, ny, 2.0);
    const auto         grips
      = loading::apply_rotating_grips(s.lattice, held_depth, true, s.dynamics);
    const double      H = ny * L, u = 1e-9;
    const StaticState expected = static_state(s, grips, u, true);
    const double      dt       = 0.9 * 2.0 / s.dynamics.max_frequency_bound();
    s.dynamics.set_time_step(dt, 2 * M_PI * std::sqrt(E / rho) / (2 * H));
    for (unsigned int k = 0; k < 40000; ++k)
      s.dynamics.step(u * std::min(1.0, k / 4000.0));
    EXPECT_NEAR(s.dynamics.bar_force_sum(grips.lower, 1) / expected.reaction,
                1.0,
                1e-6);
    EXPECT_NEAR(s.dynamics.platen_rotation(0) / expected.lower, 1.0, 1e-5);
    EXPECT_NEAR(s.dynamics.platen_rotation(1) / expected.upper, 1.0, 1e-5);
    // At rest: no moment about either hinge.
    for (unsigned int p = 0; p < 2; ++p)
      EXPECT_LT(std::abs(s.dynamics.platen_moment(p)),
                1e-6 * expected.reaction * nx * L);
    // A held centre below the upper face moved rigidly with the platen.
    const std::uint32_t c     = s.lattice.centre_node(0, ny - 1, 0);
    const double        theta = s.dynamics.platen_rotation(1);
    const double       *X     = s.lattice.reference_position.data() + 3 * c;
    if (held_depth > 0)
    {
      EXPECT_EQ(s.dynamics.dof_kind(3 * c), DofKind::driven);
      EXPECT_DOUBLE_EQ(s.dynamics.position[3 * c], X[0] - theta * (X[1] - H));
      EXPECT_DOUBLE_EQ(s.dynamics.position[3 * c + 1],
                       X[1] + (u + theta * (X[0] - 0.5 * nx * L)));
    }
    else
      EXPECT_EQ(s.dynamics.dof_kind(3 * c), DofKind::free);
  }
}

TEST(RotatingGrips, StableStepAndEnergyBalanceIntoFracture)
{
  // Scattered weak bars, pulled until bars break: the platens tilt, and the
  // balance closes with their kinetic energy and damping counted.
  const unsigned int  n = 12;
  lattice::Lattice    lat({n, n, 1, L}, nu, rho, true);
  std::vector<double> eps_p(lat.n_bars()), eps_r(lat.n_bars());
  std::mt19937_64     rng(3);
  std::uniform_real_distribution<double> w(0.5e-4, 1.5e-4);
  for (std::size_t b = 0; b < lat.n_bars(); ++b)
  {
    eps_p[b] = w(rng);
    eps_r[b] = 3 * eps_p[b];
  }
  LatticeDynamics fixed(lat, E, eps_p, eps_r);
  loading::apply_fixed_grips(lat, 0.0, true, fixed);
  const double    bound_fixed = fixed.max_frequency_bound();
  LatticeDynamics dyn(lat, E, eps_p, eps_r);
  loading::apply_rotating_grips(lat, 0.0, true, dyn);
  // The platens' rows of the Gershgorin bound: higher than the free nodes'
  // alone, but not by much.
  const double bound = dyn.max_frequency_bound();
  EXPECT_GE(bound, bound_fixed * (1 - 1e-12));
  EXPECT_LT(bound, 1.5 * bound_fixed);
  std::cout << "frequency bound rotating / fixed = " << bound / bound_fixed
            << "\n";
  const double H  = n * L;
  const double dt = 0.9 * 2.0 / bound;
  dyn.set_time_step(dt, 2 * 0.05 * M_PI * std::sqrt(E / rho) / (2 * H));
  const unsigned int                 steps = 4000;
  const loading::DisplacementHistory history(4e-4 * H / (steps * dt), 200 * dt);
  for (unsigned int k = 1; k <= steps; ++k)
    dyn.step(history.displacement(k * dt));
  const auto e = dyn.energies();
  std::cout << dyn.bar_counts().broken << " broken bars, platen rotations "
            << dyn.platen_rotation(0) << ", " << dyn.platen_rotation(1)
            << " rad; balance error / W = "
            << e.balance_error() / e.external_work << "\n";
  EXPECT_GT(dyn.bar_counts().broken, 20u);
  EXPECT_GT(std::abs(dyn.platen_rotation(1)), 1e-7);
  EXPECT_LT(std::abs(e.balance_error()), 0.01 * e.external_work);
}
