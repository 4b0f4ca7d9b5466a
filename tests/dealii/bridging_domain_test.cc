// Tests of the bridging domain coupling (doc/model.md §8, issue 4).
// Expected numbers:
// - patch test: a uniform strain eps_yy (plane strain, rollers on the lateral
//   faces, so that it is an equilibrium state of the lattice and of the FE
//   alike) is an equilibrium of the coupled model. With the FE mesh aligned
//   to the modules, Q1 elements and the lattice's own cubic tensor in the FE,
//   the weighted forces obey f_fe + N^T f_lat = 0 exactly (the lattice's
//   virial splits half to corners, half to centres, which integrates a
//   trilinear function exactly; doc/hybrid.md), so with the exact multiplier
//   solve the model stays at rest to round-off, for any Poisson's ratio
//   (checked at 0.25 and 0.2). The lumped solve only approximates the
//   constraint: its residual is reported, not expected to vanish.
// - momentum: the two impulses are equal and opposite and the Q1/Q2 shape
//   functions sum to one, so sum m v is unchanged by a correction to
//   round-off, whatever the velocities, for both solvers; the exact solve
//   leaves v_lat - N v_fe = 0 to round-off and removes kinetic energy
//   r^T A^-1 r / 2 >= 0.
// - stiffness: a small plane-strain square between clamped grips, hybrid
//   against the full lattice (static solves: tests/support/static_lattice.h
//   for the lattice, HybridModel::static_stiffness() for the hybrid, and a
//   damped explicit run to rest for the hybrid's time stepping). The far
//   field has no lattice surface layer at the free lateral faces, so the
//   hybrid is a little stiffer than the lattice; doc/model.md §8 asks for
//   the same elastic stiffness, here within 2 %.
// - energy: in a coupled elastic run (smooth ramp, mass-proportional
//   damping) the external work equals elastic + kinetic + damped + the work
//   taken up by the constraint forces. Issue 4 asks for 1 %; velocity
//   Verlet with trapezoidal work terms closes it up to O(dt^2) boundary
//   terms, so the test holds it to 1e-6 of W.
// Every test runs with both far fields (Coupling/Far field dimension 3:
// hexahedra; 2: plane-strain quadrilaterals on a graded quadtree with
// hanging nodes) to the same tolerances: the 2D field is the 3D one
// restricted to z-independent displacements with u_z = 0, so the patch test
// is exact for the same reason, and the hanging nodes (kept two cells away
// from the overlap) are condensed out of K, M and N.
#include <ldemfem/coupling/hybrid_model.h>
#include <ldemfem/fe/elastic_far_field.h>
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/loading/displacement_history.h>
#include <ldemfem/loading/grips.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include "hybrid_states.h"

#include "mpi_environment.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "static_lattice.h"

using namespace ldemfem;
using coupling::ConstraintSolver;
using coupling::HybridModel;
using coupling::HybridOptions;
using ldemfem_test::zero;
using time_integration::LatticeDynamics;

namespace
{
  constexpr double E = 75e9, rho = 2700, L = 0.005;

  /// A square-ish specimen of n_x x n_H modules, one thick, lattice band of
  /// n_h modules, overlap of n_w modules.
  Parameters
  specimen(const double       nu,
           const unsigned int n_x,
           const unsigned int n_H,
           const unsigned int n_h,
           const unsigned int n_w,
           const unsigned int dim = 3)
  {
    Parameters prm;
    prm.material.youngs_modulus      = E;
    prm.material.poissons_ratio      = nu;
    prm.material.density             = rho;
    prm.lattice.module_size          = L;
    prm.specimen.width               = n_x * L;
    prm.specimen.height              = n_H * L;
    prm.specimen.thickness           = L;
    prm.specimen.plane_strain        = true;
    prm.coupling.enabled             = true;
    prm.coupling.lattice_height      = n_h * L;
    prm.coupling.overlap_width       = n_w * L;
    prm.coupling.far_field_dimension = dim;
    // Clamped faces, as full_lattice_stiffness() by default; the tests of
    // the sliding grips set their own.
    prm.grips.lateral_restraint = GripParameters::LateralRestraint::both_faces;
    return prm;
  }

  /// The lattice band, its (elastic) dynamics and the hybrid model.
  struct Hybrid
  {
    Hybrid(const Parameters &p, const HybridOptions &options)
      : prm(p)
      , lat(coupling::HybridGeometry::from(prm).lattice_grid(),
            prm.material.poissons_ratio,
            prm.material.density)
      , dyn(lat,
            E,
            std::vector<double>(lat.n_bars(), 1.0),
            std::vector<double>(lat.n_bars(), 2.0))
      , model(prm, dyn, options)
    {
    }
    Parameters       prm;
    lattice::Lattice lat;
    LatticeDynamics  dyn;
    HybridModel      model;
  };

} // namespace

// ------------------------------------------------------------ patch test --

class PatchTest : public ::testing::TestWithParam<double>
{
};

TEST_P(PatchTest, LinearForcesBalanceToRoundOff)
{
  const double nu = GetParam();
  const double e  = 1e-4;
  for (const unsigned int dim : {3u, 2u})
    for (const unsigned int degree : {1u, 2u})
    {
      HybridOptions options;
      options.lateral_rollers = true;
      options.fe_degree       = degree;
      // 2D: tall enough for a graded far field with hanging nodes.
      Hybrid h(dim == 3 ? specimen(nu, 6, 24, 12, 3)
                        : specimen(nu, 8, 48, 12, 3, 2),
               options);
      if (dim == 2)
      {
        EXPECT_GT(h.model.far_field(0).n_constrained_dofs(), 0u);
      }
      const double H = h.prm.specimen.height;
      ldemfem_test::set_uniform_strain(h.model, e, H);
      const auto r = h.model.linear_force_residual();
      std::printf("%uD nu %.2f Q%u: linear residual f_fe + N^T f_lat %.3e N, "
                  "weighted lattice forces up to %.3e N, ratio %.2e\n",
                  dim,
                  nu,
                  degree,
                  r[0],
                  r[1],
                  r[0] / r[1]);
      EXPECT_GT(r[1], 1.0); // the weights make the lattice forces nonzero
      // Round-off: positions are stored absolute, so a displacement carries an
      // error of about eps |x| <= eps H, times a bar stiffness E A_l / L, over
      // a few tens of terms.
      const double round_off
        = 16 * DBL_EPSILON * H * E * h.lat.module_area.longitudinal / L;
      if (degree == 1)
      {
        EXPECT_LT(r[0], round_off);
      }
      else
      {
        EXPECT_GT(r[0], 1e-3 * r[1]); // Q2: not a patch-test-exact pair
      }
    }
}

TEST_P(PatchTest, UniformStrainStaysAtRest)
{
  const double nu = GetParam();
  // The lattice is geometrically nonlinear (bar strains from the current
  // lengths) and the FE linear, so at a finite strain e the forces differ by
  // O(e) relative: the residual speed over the corrected trial speed must
  // fall in proportion to e with the exact solve.
  for (const unsigned int dim : {3u, 2u})
  {
    std::array<double, 2> ratio{};
    for (const ConstraintSolver solver :
         {ConstraintSolver::exact, ConstraintSolver::lumped})
      for (unsigned int k = 0; k < 2; ++k)
      {
        const double  e = k == 0 ? 1e-4 : 1e-6;
        HybridOptions options;
        options.lateral_rollers = true;
        options.solver          = solver;
        Hybrid h(dim == 3 ? specimen(nu, 6, 24, 12, 3)
                          : specimen(nu, 8, 48, 12, 3, 2),
                 options);
        const double H = h.prm.specimen.height;
        ldemfem_test::set_uniform_strain(h.model, e, H);
        const double dt = 0.9 * 2.0 / h.model.max_frequency_bound();
        h.model.set_time_step(dt, 0.0);
        h.model.step(e * H);
        // The correction cancelled trial velocities of this size:
        const double trial     = h.model.last_lattice_correction();
        const double after_one = h.model.max_speed();
        for (int n = 1; n < 200; ++n)
          h.model.step(e * H);
        const double after_200 = h.model.max_speed();
        std::printf("%uD nu %.2f %s e %.0e: trial speed corrected %.3e m/s; "
                    "largest speed after 1 step %.3e m/s (ratio %.2e), after "
                    "200 steps %.3e m/s\n",
                    dim,
                    nu,
                    solver == ConstraintSolver::exact ? "exact " : "lumped",
                    e,
                    trial,
                    after_one,
                    after_one / trial,
                    after_200);
        EXPECT_GT(trial, 1e-3 * e * std::sqrt(E / rho));
        if (solver == ConstraintSolver::exact)
          ratio[k] = after_one / trial;
      }
    EXPECT_LT(ratio[1], 0.02 * ratio[0]);
    EXPECT_LT(ratio[1], 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(Nu,
                         PatchTest,
                         ::testing::Values(0.25, 0.2),
                         [](const auto &info) {
                           return info.param == 0.25 ? std::string("nu025")
                                                     : std::string("nu020");
                         });

// --------------------------------------------------------------- momentum --

TEST(Momentum, ConservedByTheCorrection)
{
  for (const unsigned int dim : {3u, 2u})
    for (const unsigned int degree : {1u, 2u})
      for (const ConstraintSolver solver :
           {ConstraintSolver::exact, ConstraintSolver::lumped})
      {
        HybridOptions options;
        options.fe_degree = degree;
        options.solver    = solver;
        Hybrid          h(specimen(0.25, 6, 20, 10, 3, dim), options);
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> uni(-1, 1);
        h.model.set_state(
          zero,
          [&](const std::array<double, 3> &) {
            return std::array<double, 3>{{uni(rng), uni(rng), uni(rng)}};
          },
          0.0);
        const auto c
          = ldemfem_test::velocity_correction(h.model, h.dyn, MPI_COMM_SELF);
        const std::string label
          = std::to_string(dim) + "D Q" + std::to_string(degree)
            + (solver == ConstraintSolver::exact ? " exact " : " lumped");
        c.print(label.c_str());
        for (unsigned int d = 0; d < 3; ++d)
          EXPECT_NEAR(c.after[d], c.before[d], 1e-13 * c.scale)
            << "component " << d;
        EXPECT_GT(c.residual_before, 0.1);
        EXPECT_GT(c.removed, 0.0);
        if (solver == ConstraintSolver::exact)
          EXPECT_LT(c.residual_after, 1e-12 * c.residual_before);
        else
          EXPECT_LT(c.residual_after, c.residual_before);
      }
}

// -------------------------------------------------------------- stiffness --

namespace
{
  /// Static stiffness [N/m] of the full n x n x 1 lattice between fixed
  /// grips (plane strain; clamped unless @p restraint says otherwise): the
  /// reaction at the lower grip per unit displacement of the upper one.
  double
  full_lattice_stiffness(const double                    nu,
                         const unsigned int              n,
                         const double                    held_depth = 0.0,
                         const loading::LateralRestraint restraint
                         = loading::LateralRestraint::both_faces,
                         const bool platen_links = false)
  {
    lattice::ModuleGrid g;
    g.n_x = g.n_y = n;
    g.n_z         = 1;
    g.module_size = L;
    const lattice::Lattice lat(g, nu, rho, platen_links);
    LatticeDynamics        dyn(lat,
                        E,
                        std::vector<double>(lat.n_bars(), 1.0),
                        std::vector<double>(lat.n_bars(), 2.0));
    const auto             grips
      = loading::apply_fixed_grips(lat, held_depth, true, dyn, restraint);
    const Eigen::VectorXd u = ldemfem_test::static_solution(lat, dyn, E, 1.0);
    const Eigen::VectorXd f = -(ldemfem_test::stiffness_matrix(lat, E) * u);
    double                reaction = 0;
    for (const std::uint32_t node : grips.lower)
      reaction += f[3 * node + 1];
    return reaction;
  }

  /// u1 * (1 - cos(pi t / T)) / 2 up to T, then u1.
  double
  smooth_step(const double t, const double T, const double u1)
  {
    return t < T ? 0.5 * u1 * (1.0 - std::cos(M_PI * t / T)) : u1;
  }
} // namespace

TEST(Stiffness, HybridMatchesTheFullLattice)
{
  for (const unsigned int dim : {3u, 2u})
    for (const double nu : {0.25, 0.2})
    {
      const double E_plane = E * lattice::effective_cubic_stiffness(nu)[0];
      // Relative differences hybrid / lattice - 1 for b = 20 L and 40 L, the
      // lattice band half the height, overlaps of 3 modules.
      std::array<double, 2> difference{};
      for (unsigned int k = 0; k < 2; ++k)
      {
        const unsigned int n         = k == 0 ? 20 : 40;
        const double       k_lattice = full_lattice_stiffness(nu, n);
        const double       k_held    = full_lattice_stiffness(nu, n, 0.5 * L);
        Hybrid       h(specimen(nu, n, n, n / 2, 3, dim), HybridOptions());
        const double k_hybrid = h.model.static_stiffness();
        difference[k]         = k_hybrid / k_lattice - 1;
        std::printf("%uD nu %.2f, %u x %u modules: k / (C11 T): lattice %.5f "
                    "(grips holding the first half module: %.5f), hybrid "
                    "%.5f, hybrid / lattice - 1 = %+.2f %% (FE cells %zu)\n",
                    dim,
                    nu,
                    n,
                    n,
                    k_lattice / (E_plane * L),
                    k_held / (E_plane * L),
                    k_hybrid / (E_plane * L),
                    100 * difference[k],
                    h.model.n_fe_cells());
        // The hybrid's continuum grips lie between the lattice's two ways of
        // holding its surface layer.
        EXPECT_GT(k_hybrid, k_lattice);
        EXPECT_LT(k_hybrid, k_held);
      }
      // A boundary layer of the lattice at its grips: the difference halves
      // when the specimen doubles.
      EXPECT_NEAR(difference[0] / difference[1], 2.0, 0.2);
      EXPECT_LT(difference[1], 0.02);
    }

  // The time stepping reaches the same state: ramp the grip smoothly to u1
  // over four periods of the lowest axial mode, hold, and let a critical
  // damping of that mode bring the model to rest.
  for (const unsigned int dim : {3u, 2u})
  {
    const unsigned int n = 20;
    Hybrid             h(specimen(0.25, n, n, n / 2, 3, dim), HybridOptions());
    const double       k_static = h.model.static_stiffness();
    const double       H        = n * L;
    const double       w1       = M_PI * std::sqrt(E / rho) / (2 * H);
    const double       T1       = 2 * M_PI / w1;
    const double       dt       = 0.9 * 2.0 / h.model.max_frequency_bound();
    const double       u1       = 1e-6;
    h.model.set_time_step(dt, 2.0 * w1);
    const std::size_t steps = std::lround(12 * T1 / dt);
    for (std::size_t s = 1; s <= steps; ++s)
      h.model.step(smooth_step(s * dt, 4 * T1, u1));
    const double k_lower = h.model.lower_support_force() / u1;
    const double k_upper = -h.model.upper_grip_force() / u1;
    const auto   e       = h.model.energies();
    std::printf("%uD explicit run to rest (%zu steps): k lower / static - 1 = "
                "%.1e, upper %.1e; kinetic / elastic %.1e; drift |u_lat - N "
                "u_fe| = %.1e m of u1 = %.0e m\n",
                dim,
                steps,
                k_lower / k_static - 1,
                k_upper / k_static - 1,
                e.kinetic / e.elastic,
                h.model.max_displacement_residual(),
                u1);
    EXPECT_NEAR(k_lower / k_static, 1.0, 1e-4);
    EXPECT_NEAR(k_upper / k_static, 1.0, 1e-4);
    EXPECT_LT(h.model.max_displacement_residual(), 1e-9 * u1);
  }
}

// ----------------------------------------------------------------- energy --

TEST(Energy, BalanceOfACoupledElasticRunCloses)
{
  for (const unsigned int dim : {3u, 2u})
    for (const ConstraintSolver solver :
         {ConstraintSolver::exact, ConstraintSolver::lumped})
    {
      const unsigned int n = 20;
      HybridOptions      options;
      options.solver = solver;
      Hybrid       h(specimen(0.25, n, n, 10, 3, dim), options);
      const double H  = n * L;
      const double c  = std::sqrt(E / rho);
      const double w1 = M_PI * c / (2 * H);
      const double dt = 0.9 * 2.0 / h.model.max_frequency_bound();
      // The simulator's loading: strain rate 1/s reached over a ramp of four
      // wave transits, damping ratio 0.05 of the lowest axial mode.
      const loading::DisplacementHistory history(1.0 * H, 4 * H / c);
      h.model.set_time_step(dt, 2 * 0.05 * w1);
      double worst = 0;
      for (std::size_t s = 1;; ++s)
      {
        const double u = history.displacement(s * dt);
        h.model.step(u);
        const auto e = h.model.energies();
        if (u > 2e-5 * H) // past the first tenth of the run
          worst
            = std::max(worst, std::abs(e.balance_error()) / e.external_work);
        if (u > 2e-4 * H)
          break;
      }
      const auto p = h.model.energy_parts();
      const auto e = h.model.energies();
      std::printf("%uD %s: W = %.4e J; elastic lattice %.4e, FE %.4e; kinetic "
                  "%.3e; damping %.3e; coupling %.3e J (%.2e of W); balance "
                  "error %.2e of W (worst over the last 90 %% %.2e); drift "
                  "|u_lat - N u_fe| %.1e m\n",
                  dim,
                  solver == ConstraintSolver::exact ? "exact " : "lumped",
                  e.external_work,
                  p.lattice.elastic,
                  p.fe.elastic,
                  p.lattice.kinetic + p.fe.kinetic,
                  p.lattice.damping + p.fe.damping,
                  p.coupling,
                  p.coupling / e.external_work,
                  e.balance_error() / e.external_work,
                  worst,
                  h.model.max_displacement_residual());
      // Issue 4 asks for 1 %; the bookkeeping is exact up to the O(dt^2)
      // boundary terms of velocity Verlet, so hold it to far less: a missing
      // term (e.g. the damping of the corrected velocities, 0.4 % here) fails.
      EXPECT_LT(std::abs(e.balance_error()), 1e-6 * e.external_work);
      EXPECT_LT(worst, 1e-4); // the boundary terms weigh more while W is small
      EXPECT_NEAR(p.balance_error(), e.balance_error(), 1e-9 * e.external_work);
    }
}

// ------------------------------------------- frictionless and lower grips --
//
// Grips/Lateral restraint on the hybrid's FE faces (fe::FaceSlip): false
// lets both faces slide in x (the middle held), lower clamps the lower face
// and lets the upper one slide. 20 x 40 modules, band 10, overlaps 3: in 2D
// both far fields' outer faces have an odd number of coarse cells, so their
// middle W/2 = 10 L is the midpoint of a face edge, held by the constraint
// u_b = -u_a (one constrained DOF more per far field than when clamped).

namespace
{
  using Restraint = GripParameters::LateralRestraint;

  loading::LateralRestraint
  lattice_restraint(const Restraint r)
  {
    return r == Restraint::none ? loading::LateralRestraint::none
                                : (r == Restraint::lower_face
                                     ? loading::LateralRestraint::lower_face
                                     : loading::LateralRestraint::both_faces);
  }

  const char *
  restraint_name(const Restraint r)
  {
    return r == Restraint::none
             ? "false"
             : (r == Restraint::lower_face ? "lower" : "true");
  }

  std::size_t
  constrained_fe_dofs(const HybridModel &m)
  {
    return m.far_field(0).n_constrained_dofs()
           + m.far_field(1).n_constrained_dofs();
  }
} // namespace

TEST(Stiffness, HybridWithSlidingGripsMatchesTheFullLattice)
{
  // Against the full lattice with the same grips. Without platen links
  // (the lattice of Stiffness.HybridMatchesTheFullLattice) the lattice's
  // boundary layer at its gripped faces makes it softer, by an amount that
  // halves when b doubles, as with clamped grips (+2.9 % there at 20 L).
  // With the platen links (Grips/Platen links, the simulator's default)
  // that layer is completed, and between frictionless platens a lattice
  // plate is the uniaxial continuum narrowed by its surface layer on the
  // free sides, L / (8 sqrt 3) (doc/model.md §2b): the hybrid, whose far
  // fields have no such layer, is stiffer by about that share of the width
  // times the share of the height the far fields take, 0.07 L / b times
  // 0.5 to 0.65: +0.18 to +0.23 % at 20 L. Measured +0.16 to +0.27 % at
  // 20 L and +0.08 to +0.14 % at 40 L (both grips, nu 0.25 and 0.2, 2D
  // and 3D); the test holds it within 0.5 % and 0.25 %.
  for (const unsigned int dim : {3u, 2u})
    for (const double nu : {0.25, 0.2})
      for (const Restraint restraint : {Restraint::none, Restraint::lower_face})
      {
        const double E_plane = E * lattice::effective_cubic_stiffness(nu)[0];
        std::array<double, 2> difference{}, with_links{};
        for (unsigned int k = 0; k < 2; ++k)
        {
          const unsigned int n = k == 0 ? 20 : 40;
          const double       k_lattice
            = full_lattice_stiffness(nu, n, 0.0, lattice_restraint(restraint));
          const double k_links = full_lattice_stiffness(
            nu, n, 0.0, lattice_restraint(restraint), true);
          Parameters prm              = specimen(nu, n, n, n / 2, 3, dim);
          prm.grips.lateral_restraint = restraint;
          Hybrid       h(prm, HybridOptions());
          const double k_hybrid = h.model.static_stiffness();
          difference[k]         = k_hybrid / k_lattice - 1;
          with_links[k]         = k_hybrid / k_links - 1;
          std::printf("%uD nu %.2f, Lateral restraint = %s, %u x %u "
                      "modules: k / (C11 T): lattice %.5f, with platen "
                      "links %.5f, hybrid %.5f, hybrid / lattice - 1 = "
                      "%+.3f %%, against the lattice with platen links "
                      "%+.3f %%\n",
                      dim,
                      nu,
                      restraint_name(restraint),
                      n,
                      n,
                      k_lattice / (E_plane * L),
                      k_links / (E_plane * L),
                      k_hybrid / (E_plane * L),
                      100 * difference[k],
                      100 * with_links[k]);
        }
        EXPECT_NEAR(difference[0] / difference[1], 2.0, 0.2);
        EXPECT_LT(difference[1], 0.025);
        for (unsigned int k = 0; k < 2; ++k)
          EXPECT_GT(with_links[k], 0.0);
        EXPECT_LT(with_links[0], 0.005);
        EXPECT_LT(with_links[1], 0.0025);
        EXPECT_NEAR(with_links[0] / with_links[1], 2.0, 0.5);
      }

  // The time stepping reaches the static state (frictionless, 20 x 40,
  // the lower face's middle held by the constraint in 2D).
  for (const unsigned int dim : {3u, 2u})
  {
    Parameters prm              = specimen(0.25, 20, 40, 10, 3, dim);
    prm.grips.lateral_restraint = Restraint::none;
    Hybrid       h(prm, HybridOptions());
    Parameters   clamped_prm = specimen(0.25, 20, 40, 10, 3, dim);
    const Hybrid clamped(clamped_prm, HybridOptions());
    if (dim == 2) // both faces have coarse cells, an odd number across
    {
      EXPECT_EQ(constrained_fe_dofs(h.model),
                constrained_fe_dofs(clamped.model) + 2);
    }
    const double k_static = h.model.static_stiffness();
    const double H        = 40 * L;
    const double w1       = M_PI * std::sqrt(E / rho) / (2 * H);
    const double T1       = 2 * M_PI / w1;
    const double dt       = 0.9 * 2.0 / h.model.max_frequency_bound();
    const double u1       = 1e-6;
    h.model.set_time_step(dt, 2.0 * w1);
    const std::size_t steps = std::lround(12 * T1 / dt);
    for (std::size_t s = 1; s <= steps; ++s)
      h.model.step(smooth_step(s * dt, 4 * T1, u1));
    const double k_lower   = h.model.lower_support_force() / u1;
    const double k_upper   = -h.model.upper_grip_force() / u1;
    const double k_clamped = clamped.model.static_stiffness();
    std::printf("%uD frictionless, 20 x 40: static k = %.6g N/m (clamped "
                "%.6g, %+.2f %%); explicit run to rest (%zu steps): k lower / "
                "static - 1 = %.1e, upper %.1e; drift |u_lat - N u_fe| = "
                "%.1e m; FE constrained DOFs %zu (clamped %zu)\n",
                dim,
                k_static,
                k_clamped,
                100 * (k_clamped / k_static - 1),
                steps,
                k_lower / k_static - 1,
                k_upper / k_static - 1,
                h.model.max_displacement_residual(),
                constrained_fe_dofs(h.model),
                constrained_fe_dofs(clamped.model));
    EXPECT_NEAR(k_lower / k_static, 1.0, 1e-4);
    EXPECT_NEAR(k_upper / k_static, 1.0, 1e-4);
    // Round-off of the absolute positions over 5397 steps (9e-16 m
    // measured; see RotatingGrips below).
    EXPECT_LT(h.model.max_displacement_residual(), 1e-8 * u1);
    EXPECT_GT(k_clamped, k_static);
  }
}

TEST(Energy, BalanceWithSlidingGripsCloses)
{
  // As Energy.BalanceOfACoupledElasticRunCloses, between frictionless
  // platens and with the lower face clamped only, to the same tolerances.
  for (const unsigned int dim : {3u, 2u})
    for (const Restraint restraint : {Restraint::none, Restraint::lower_face})
    {
      Parameters prm              = specimen(0.25, 20, 40, 10, 3, dim);
      prm.grips.lateral_restraint = restraint;
      Hybrid       h(prm, HybridOptions());
      const double H  = 40 * L;
      const double c  = std::sqrt(E / rho);
      const double w1 = M_PI * c / (2 * H);
      const double dt = 0.9 * 2.0 / h.model.max_frequency_bound();
      const loading::DisplacementHistory history(1.0 * H, 4 * H / c);
      h.model.set_time_step(dt, 2 * 0.05 * w1);
      double worst = 0;
      for (std::size_t s = 1;; ++s)
      {
        const double u = history.displacement(s * dt);
        h.model.step(u);
        const auto e = h.model.energies();
        if (u > 2e-5 * H) // past the first tenth of the run
          worst
            = std::max(worst, std::abs(e.balance_error()) / e.external_work);
        if (u > 2e-4 * H)
          break;
      }
      const auto p = h.model.energy_parts();
      const auto e = h.model.energies();
      std::printf("%uD Lateral restraint = %s: W = %.4e J; elastic lattice "
                  "%.4e, FE %.4e; kinetic %.3e; damping %.3e; coupling %.3e "
                  "J (%.2e of W); balance error %.2e of W (worst over the "
                  "last 90 %% %.2e); drift |u_lat - N u_fe| %.1e m\n",
                  dim,
                  restraint_name(restraint),
                  e.external_work,
                  p.lattice.elastic,
                  p.fe.elastic,
                  p.lattice.kinetic + p.fe.kinetic,
                  p.lattice.damping + p.fe.damping,
                  p.coupling,
                  p.coupling / e.external_work,
                  e.balance_error() / e.external_work,
                  worst,
                  h.model.max_displacement_residual());
      EXPECT_LT(std::abs(e.balance_error()), 1e-6 * e.external_work);
      EXPECT_LT(worst, 1e-4);
      EXPECT_NEAR(p.balance_error(), e.balance_error(), 1e-9 * e.external_work);
    }
}

// --------------------------------------------------------- rotating grips --
//
// Grips/Type = rotating on the hybrid's FE faces (fe::FarFieldSettings::
// bottom_hinged, top_hinged): each outer face a rigid platen hinged at its
// middle, the lower hinge at rest, the upper one pulled, as the lattice's
// (doc/model.md §2c). A symmetric specimen keeps them level, so the band's
// bars left of x = W/2 are made twice as stiff (by hand, before the first
// step): the stiffer side carries more, and the platens turn so that no
// moment is left about either hinge. Expected: the static solve with the two
// rotations as unknowns (HybridModel::static_stiffness()) turns the platens
// by equal and opposite angles, is softer than with fixed grips (the
// rotation relieves the stiff side; beam theory for a whole strip of two
// materials side by side: 11/12 of the fixed stiffness, here only the band
// is two materials, so between 11/12 and 1), and the explicit run to rest
// settles on it: reaction to 1e-4, rotations to 1e-4, moments to 1e-6 of
// the reaction times W, the bridged nodes drift by round-off only; the
// energy balance of a loaded run, with the
// platens' kinetic energy and damping, closes to 1e-6 of the work as in
// Energy.BalanceOfACoupledElasticRunCloses.

namespace
{
  /// Double the stiffness of the lattice bars whose midpoint lies left of
  /// x = W/2.
  void
  stiffen_left_half(Hybrid &h)
  {
    const auto  &X = h.lat.reference_position;
    const double W = h.prm.specimen.width;
    for (std::size_t b = 0; b < h.lat.n_bars(); ++b)
    {
      const std::size_t a = h.lat.bar_nodes[2 * b],
                        c = h.lat.bar_nodes[2 * b + 1];
      if (0.5 * (X[3 * a] + X[3 * c]) < 0.5 * W)
        h.dyn.bar_states().scale_stiffness(b, 2.0);
    }
  }
} // namespace

TEST(RotatingGrips, ExplicitRunSettlesOnTheStaticRotations)
{
  for (const unsigned int dim : {3u, 2u})
    for (const Restraint restraint : {Restraint::both_faces, Restraint::none})
    {
      Parameters prm              = specimen(0.25, 20, 40, 10, 3, dim);
      prm.grips.lateral_restraint = restraint;
      Parameters fixed_prm        = prm;
      prm.grips.type              = "rotating";
      Hybrid h(prm, HybridOptions());
      Hybrid fixed(fixed_prm, HybridOptions());
      stiffen_left_half(h);
      stiffen_left_half(fixed);
      ASSERT_EQ(h.model.n_platens(), 2u);
      EXPECT_EQ(fixed.model.n_platens(), 0u);
      const double k_static = h.model.static_stiffness();
      const auto   theta    = h.model.static_platen_rotations();
      const double k_fixed  = fixed.model.static_stiffness();
      const double H = 40 * L, W = 20 * L;
      const double w1 = M_PI * std::sqrt(E / rho) / (2 * H);
      const double T1 = 2 * M_PI / w1;
      const double dt = 0.9 * 2.0 / h.model.max_frequency_bound();
      const double u1 = 1e-6;
      h.model.set_time_step(dt, 2.0 * w1);
      const std::size_t steps = std::lround(12 * T1 / dt);
      for (std::size_t s = 1; s <= steps; ++s)
        h.model.step(smooth_step(s * dt, 4 * T1, u1));
      const double                k_lower = h.model.lower_support_force() / u1;
      const double                k_upper = -h.model.upper_grip_force() / u1;
      const std::array<double, 2> rotation{
        {h.model.platen_rotation(0), h.model.platen_rotation(1)}};
      const double                moment_scale = k_static * u1 * W;
      const std::array<double, 2> moment{
        {h.model.far_field(0).platen_moment(0),
         h.model.far_field(1).platen_moment(0)}};
      std::printf("%uD rotating, Lateral restraint = %s: static k = %.6g N/m "
                  "(fixed grips %.6g, ratio %.5f), rotations %.4e, %.4e "
                  "rad/m; explicit run to rest (%zu steps): k lower / "
                  "static - 1 = %.1e, upper %.1e, rotations / static - 1 = "
                  "%.1e, %.1e, moments %.1e, %.1e of k u W\n",
                  dim,
                  restraint_name(restraint),
                  k_static,
                  k_fixed,
                  k_static / k_fixed,
                  theta[0],
                  theta[1],
                  steps,
                  k_lower / k_static - 1,
                  k_upper / k_static - 1,
                  rotation[0] / (theta[0] * u1) - 1,
                  rotation[1] / (theta[1] * u1) - 1,
                  moment[0] / moment_scale,
                  moment[1] / moment_scale);
      EXPECT_LT(k_static, k_fixed);
      EXPECT_GT(k_static, 11.0 / 12.0 * k_fixed);
      EXPECT_GT(std::abs(theta[0]), 1e-3 / H); // turns visibly
      EXPECT_NEAR(theta[1], -theta[0], 1e-6 * std::abs(theta[0]));
      EXPECT_NEAR(k_lower / k_static, 1.0, 1e-4);
      EXPECT_NEAR(k_upper / k_static, 1.0, 1e-4);
      for (unsigned int p = 0; p < 2; ++p)
      {
        EXPECT_NEAR(rotation[p] / (theta[p] * u1), 1.0, 1e-4) << p;
        EXPECT_LT(std::abs(moment[p]), 1e-6 * moment_scale) << p;
      }
      // Round-off of the absolute positions (|x| up to H = 0.2 m, eps H =
      // 4e-17 m) over 7632 steps: 1-2e-15 m measured.
      EXPECT_LT(h.model.max_displacement_residual(), 1e-8 * u1);
    }
}

TEST(RotatingGrips, EnergyBalanceCloses)
{
  for (const unsigned int dim : {3u, 2u})
    for (const Restraint restraint : {Restraint::both_faces, Restraint::none})
    {
      Parameters prm              = specimen(0.25, 20, 40, 10, 3, dim);
      prm.grips.lateral_restraint = restraint;
      prm.grips.type              = "rotating";
      Hybrid h(prm, HybridOptions());
      stiffen_left_half(h);
      const double H  = 40 * L;
      const double c  = std::sqrt(E / rho);
      const double w1 = M_PI * c / (2 * H);
      const double dt = 0.9 * 2.0 / h.model.max_frequency_bound();
      const loading::DisplacementHistory history(1.0 * H, 4 * H / c);
      h.model.set_time_step(dt, 2 * 0.05 * w1);
      double worst = 0;
      for (std::size_t s = 1;; ++s)
      {
        const double u = history.displacement(s * dt);
        h.model.step(u);
        const auto e = h.model.energies();
        if (u > 2e-5 * H)
          worst
            = std::max(worst, std::abs(e.balance_error()) / e.external_work);
        if (u > 2e-4 * H)
          break;
      }
      const auto e = h.model.energies();
      std::printf("%uD rotating, Lateral restraint = %s: W = %.4e J, "
                  "rotations %.3e, %.3e rad, balance error %.2e of W (worst "
                  "over the last 90 %% %.2e)\n",
                  dim,
                  restraint_name(restraint),
                  e.external_work,
                  h.model.platen_rotation(0),
                  h.model.platen_rotation(1),
                  e.balance_error() / e.external_work,
                  worst);
      EXPECT_GT(std::abs(h.model.platen_rotation(0)), 1e-8);
      EXPECT_LT(std::abs(e.balance_error()), 1e-6 * e.external_work);
      EXPECT_LT(worst, 1e-4);
    }
}
