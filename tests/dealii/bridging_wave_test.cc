// A smooth longitudinal pulse crossing the bridging domain from the lattice
// into the finite elements (doc/model.md §8: "a long wave crosses the
// overlap with small reflection"; issue 4 (d)).
//
// Set-up: a column two modules wide, one thick, plane strain, rollers on the
// lateral faces, so the pulse is a 1D plane P wave of speed
// c = sqrt(C11 / rho) in the lattice (long waves) and in the FE alike. The
// FE mesh is uniform with cells of one module. The pulse is
// u_y = A cos^4(pi s / lambda), |s| < lambda / 2, s = y - y_c - c t, started
// with v = -c u_y' so that it runs up only; A is tiny (linear regime).
// After it has crossed the upper overlap and every reflection it caused has
// left the overlap downward, the energy left in the lattice is the reflected
// energy R, the energy in the FE the transmitted energy T; the step is
// undamped, so R + T = 1 up to the work taken by the constraint.
//
// Expected numbers: perfect transmission would give R = 0. Issue 4 asks for
// R < 2 % for wavelengths of at least 10 FE cells. The pulse
// cos^4(pi s / lambda) = (3 + 4 cos(2 pi s / lambda) + cos(4 pi s /
// lambda)) / 8 on its support lambda holds the wavelengths lambda and
// lambda / 2. At lambda = 5 cells both discretisations are at their
// resolution limit (omega dt ~ 1, a dispersive lattice for which the
// initial condition is not a one-way wave, and slow components still in the
// lattice at the end are counted as reflected), so there the table is
// printed but not checked. The table of R against lambda and the overlap
// width w goes to doc/hybrid.md. Both far fields (3D hexahedra, 2D plane
// strain) are checked on uniform cells; the 2D field is also run on its
// graded quadtree (cells of one module over the overlap and two beyond,
// then of two modules, the widest the two-module column allows), where the
// check applies to pulses of at least 10 of the largest cells (20 h).
#include <ldemfem/coupling/hybrid_model.h>
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include "mpi_environment.h"

#include <cmath>
#include <memory>

using namespace ldemfem;
using coupling::ConstraintSolver;
using coupling::HybridModel;
using coupling::HybridOptions;
using time_integration::LatticeDynamics;

namespace
{
  constexpr double E = 75e9, rho = 2700, L = 0.005, nu = 0.25;

  struct Crossing
  {
    double reflected, transmitted, constraint;
  };

  /// Send a pulse of length @p n_lambda modules through an overlap of
  /// @p n_w modules.
  Crossing
  cross(const unsigned int     n_lambda,
        const unsigned int     n_w,
        const ConstraintSolver solver,
        const unsigned int     degree = 1,
        const unsigned int     dim    = 3,
        const bool             graded = false)
  {
    // Pure lattice band long enough for the pulse and its reflections,
    // far fields long enough that the transmitted pulse does not come back.
    const unsigned int n_mid = 3 * n_w + n_lambda + 4;
    const unsigned int n_h   = n_mid + 2 * n_w;
    const unsigned int n_fe  = 2 * n_w + n_lambda + 4; // below and above
    Parameters         prm;
    prm.material.youngs_modulus      = E;
    prm.material.poissons_ratio      = nu;
    prm.material.density             = rho;
    prm.lattice.module_size          = L;
    prm.specimen.width               = 2 * L;
    prm.specimen.height              = (2 * n_fe + n_h) * L;
    prm.specimen.thickness           = L;
    prm.coupling.enabled             = true;
    prm.coupling.lattice_height      = n_h * L;
    prm.coupling.overlap_width       = n_w * L;
    prm.coupling.far_field_dimension = dim;
    HybridOptions options;
    options.solver           = solver;
    options.fe_degree        = degree;
    options.lateral_rollers  = true;
    options.fe_growth        = 1.0; // uniform cells: no grading reflections
    options.fe_max_cell_size = graded ? 0.0 : L;

    const auto             geometry = coupling::HybridGeometry::from(prm);
    const lattice::Lattice lat(geometry.lattice_grid(), nu, rho);
    LatticeDynamics        dyn(lat,
                        E,
                        std::vector<double>(lat.n_bars(), 1.0),
                        std::vector<double>(lat.n_bars(), 2.0));
    HybridModel            model(prm, dyn, options);

    const double c
      = std::sqrt(E * lattice::effective_cubic_stiffness(nu)[0] / rho);
    const double y1     = geometry.lattice_bottom + geometry.lattice_height;
    const double lambda = n_lambda * L;
    const double y_c    = y1 - (n_w + 1) * L - 0.5 * lambda;
    const double A      = 1e-9;
    auto         shape  = [&](const double s, const bool derivative)
    {
      if (std::abs(s) >= 0.5 * lambda)
        return 0.0;
      const double k = M_PI / lambda, co = std::cos(k * s);
      return derivative ? -4.0 * A * k * co * co * co * std::sin(k * s)
                        : A * co * co * co * co;
    };
    model.set_state(
      [&](const std::array<double, 3> &x) {
        return std::array<double, 3>{{0, shape(x[1] - y_c, false), 0}};
      },
      [&](const std::array<double, 3> &x) {
        return std::array<double, 3>{{0, -c * shape(x[1] - y_c, true), 0}};
      },
      0.0);
    const auto   e0 = model.energy_parts();
    const double total0
      = e0.lattice.elastic + e0.lattice.kinetic + e0.fe.elastic + e0.fe.kinetic;
    EXPECT_LT(e0.fe.elastic + e0.fe.kinetic, 1e-12 * total0);

    const double dt = 0.9 * 2.0 / model.max_frequency_bound();
    model.set_time_step(dt, 0.0);
    const double T = (3 * n_w + n_lambda + 2) * L / c;
    for (double t = 0; t < T; t += dt)
      model.step(0.0);
    const auto e = model.energy_parts();
    return {(e.lattice.elastic + e.lattice.kinetic) / total0,
            (e.fe.elastic + e.fe.kinetic) / total0,
            e.coupling / total0};
  }
} // namespace

TEST(Wave, ReflectionAgainstWavelengthAndOverlapWidth)
{
  for (const unsigned int dim : {3u, 2u})
  {
    std::printf("%uD: reflected energy R [%%] (transmitted T, constraint work "
                "C) of a cos^4 pulse of length lambda, Q1 cells of one "
                "module\n",
                dim);
    std::printf("%-8s %-6s %-28s %-28s\n",
                "lambda/h",
                "w/h",
                "exact: R (T, C)",
                "lumped: R (T, C)");
    for (const unsigned int n_lambda : {5u, 10u, 20u, 40u})
      for (const unsigned int n_w : {2u, 4u, 8u})
      {
        const Crossing x
          = cross(n_lambda, n_w, ConstraintSolver::exact, 1, dim);
        const Crossing y
          = cross(n_lambda, n_w, ConstraintSolver::lumped, 1, dim);
        std::printf("%-8u %-6u %6.3f (%.4f, %+.1e)    %6.3f (%.4f, %+.1e)\n",
                    n_lambda,
                    n_w,
                    100 * x.reflected,
                    x.transmitted,
                    x.constraint,
                    100 * y.reflected,
                    y.transmitted,
                    y.constraint);
        if (n_lambda < 10)
          continue; // below the resolution of both models: see the header
        // Undamped: the energy is found again on either side.
        EXPECT_NEAR(x.reflected + x.transmitted + x.constraint, 1.0, 1e-3);
        EXPECT_LT(x.reflected, 0.02);
        EXPECT_LT(y.reflected, 0.02);
      }
    for (const unsigned int n_lambda : {10u, 20u})
    {
      const Crossing x = cross(n_lambda, 4, ConstraintSolver::exact, 2, dim);
      std::printf("%uD Q2, lambda/h %u, w/h 4, exact: R = %.3f %% (T %.4f, C "
                  "%+.1e)\n",
                  dim,
                  n_lambda,
                  100 * x.reflected,
                  x.transmitted,
                  x.constraint);
      EXPECT_LT(x.reflected, 0.02);
    }
  }
  // 2D on the graded quadtree.
  for (const unsigned int n_lambda : {10u, 20u, 40u})
  {
    const Crossing x = cross(n_lambda, 4, ConstraintSolver::exact, 1, 2, true);
    std::printf("2D graded (cells of h and 2 h), Q1, lambda/h %u, w/h 4, "
                "exact: R = %.3f %% (T %.4f, C %+.1e)\n",
                n_lambda,
                100 * x.reflected,
                x.transmitted,
                x.constraint);
    if (n_lambda >= 20)
    {
      EXPECT_NEAR(x.reflected + x.transmitted + x.constraint, 1.0, 1e-3);
      EXPECT_LT(x.reflected, 0.02);
    }
  }
}
