// A straight crack through the bulk dissipates G_f times its area
// (doc/model.md §3). Where the expected numbers come from:
// - the bars a plane y = y_c between a corner plane and the next plane of
//   module centres cuts are, per module, 4 vertical edges at 1/4 share (with
//   the face and edge areas of doc/model.md §1 the edges of one row of
//   modules add up to n_x A_l), 1 vertical centre link and the 4 diagonals
//   from the corners below to the centre (doc/model.md §3);
// - each of them dissipates G_f A* = G_f (3/22) L^2 A_i/A_l when it breaks,
//   so the crack dissipates c_A (2 + 4 A_d/A_l) G_f W t
//   = (3/22)(2 + 4 * 1.2990381) = 0.98129 G_f W t at nu = 1/4;
// - the energy balance W = U + K + D + W_f of doc/model.md §5.
// CV = 0; the bars of that cut get 0.7 eps_p and eps_r / 0.7, the same
// energy to break, so that the crack forms there and nowhere else.
// What was seen (printed by the test): all 72 bars of the cut break and no
// other; the cut dissipates 0.98129 G_f W t; before the peak (11.2 MPa, set
// by the diagonals, well above 0.7 E eps_p) every other vertical edge and
// centre link of the body softens a little, 0.018 G_f W t in all, the same
// (0.0185, 0.0180, 0.0179) at strain rates 1, 0.2 and 0.05 /s.
#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/loading/displacement_history.h>
#include <ldemfem/loading/grips.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace ldemfem;
using time_integration::LatticeDynamics;

namespace
{
  // Table 6 granite.
  constexpr double E = 75e9, nu = 0.25, rho = 2700, L = 0.005;
  constexpr double G_f = 1300, d_eq = 1.465;
  constexpr double weakening = 0.7;
} // namespace

TEST(CrackEnergy, StraightCrackDissipatesGfTimesItsArea)
{
  lattice::ModuleGrid grid;
  grid.n_x                 = 10;
  grid.n_y                 = 12;
  grid.n_z                 = 1;
  grid.module_size         = L;
  const double           W = grid.n_x * L, H = grid.n_y * L, t = grid.n_z * L;
  const lattice::Lattice lat(grid, nu, rho);
  const std::size_t      n_bars = lat.n_bars();

  // The cut: y_c a quarter module above the corner plane y = 6 L.
  const double      y_c = 6 * L + 0.25 * L;
  std::vector<char> in_cut(n_bars, 0);
  std::size_t       n_cut[3] = {0, 0, 0};
  double            cut_area = 0; // sum of A_i / A_l over the cut, [-]
  for (std::size_t b = 0; b < n_bars; ++b)
  {
    const double y0 = lat.reference_position[3 * lat.bar_nodes[2 * b] + 1];
    const double y1 = lat.reference_position[3 * lat.bar_nodes[2 * b + 1] + 1];
    if (std::min(y0, y1) < y_c && y_c < std::max(y0, y1))
    {
      in_cut[b] = 1;
      ++n_cut[static_cast<int>(lat.bar_kind[b])];
      cut_area += lat.area[b] / lat.module_area.longitudinal;
    }
  }
  const double ad_over_al
    = lat.module_area.diagonal / lat.module_area.longitudinal;
  std::printf("cut: %zu edges, %zu centre links, %zu diagonals; "
              "sum A_i/A_l = %.6f = n_x (2 + 4 A_d/A_l) = %.6f\n",
              n_cut[0],
              n_cut[1],
              n_cut[2],
              cut_area,
              grid.n_x * (2 + 4 * ad_over_al));
  // Per module 1 edge-equivalent, 1 centre link, 4 diagonals: the edges
  // are the 2 (n_x + 1) on the two z faces, with areas A_l/2 and A_l/4.
  EXPECT_EQ(n_cut[0], 2 * (grid.n_x + 1));
  EXPECT_EQ(n_cut[1], grid.n_x);
  EXPECT_EQ(n_cut[2], 4 * grid.n_x);
  EXPECT_NEAR(cut_area, grid.n_x * (2 + 4 * ad_over_al), 1e-12);

  // Strengths: CV = 0, the cut weakened at equal energy (eps_p eps_r fixed).
  const double        eps_p0 = constitutive::critical_strain(G_f, d_eq, E);
  std::vector<double> eps_p(n_bars), eps_r(n_bars);
  for (std::size_t b = 0; b < n_bars; ++b)
  {
    const double ratio = constitutive::limit_strain_ratio(d_eq,
                                                          lat.module_area.phi,
                                                          lat.rest_length(b));
    eps_p[b]           = eps_p0 * (in_cut[b] ? weakening : 1.0);
    eps_r[b]           = eps_p0 * ratio / (in_cut[b] ? weakening : 1.0);
  }
  LatticeDynamics dyn(lat, E, eps_p, eps_r);
  const auto      grips = loading::apply_fixed_grips(lat, 0.0, true, dyn);

  // Slow loading: strain rate 0.2/s (the peak comes after about 60 wave
  // transits of the height), damping ratio 0.05 of the lowest axial mode.
  const double c_wave = std::sqrt(E / rho);
  const double dt     = 0.9 * 2.0 / dyn.max_frequency_bound();
  dyn.set_time_step(dt, 2 * 0.05 * M_PI * c_wave / (2 * H));
  const loading::DisplacementHistory history(0.2 * H, 4 * H / c_wave);

  // Pull until every bar of the cut is broken (the two pieces are apart).
  // A diagonal of the cut, from y = 6 L to 6.5 L, stretches by w / 1.5 L
  // under an opening w; safety stop at twice the opening that breaks it.
  double eps_r_cut = 0;
  for (std::size_t b = 0; b < n_bars; ++b)
    if (in_cut[b])
      eps_r_cut = std::max(eps_r_cut, eps_r[b]);
  const double      u_stop     = 2 * 1.5 * L * eps_r_cut;
  const std::size_t n_cut_bars = n_cut[0] + n_cut[1] + n_cut[2];
  double            peak = 0, u = 0;
  std::size_t       steps = 0, cut_broken = 0;
  while (u < u_stop)
  {
    u = history.displacement(++steps * dt);
    dyn.step(u);
    peak = std::max(peak, dyn.bar_force_sum(grips.lower, 1) / (W * t));
    if (steps % 100 == 0)
    {
      cut_broken = 0;
      for (std::size_t b = 0; b < n_bars; ++b)
        cut_broken
          += in_cut[b]
             && dyn.bar_states().kappa()[b] >= dyn.bar_states().eps_r()[b];
      if (cut_broken == n_cut_bars)
        break;
    }
  }
  const double stress_end = dyn.bar_force_sum(grips.lower, 1) / (W * t);

  double      w_cut = 0, w_rest = 0;
  std::size_t broken_outside = 0, damaged_outside = 0;
  std::size_t broken_cut[3] = {0, 0, 0}, damaged_outside_kind[3] = {0, 0, 0};
  for (std::size_t b = 0; b < n_bars; ++b)
  {
    const double w
      = constitutive::dissipated_energy(dyn.bar_states().stiffness()[b]
                                          * lat.rest_length(b),
                                        lat.rest_length(b),
                                        dyn.bar_states().kappa()[b],
                                        dyn.bar_states().eps_p()[b],
                                        dyn.bar_states().eps_r()[b]);
    (in_cut[b] ? w_cut : w_rest) += w;
    const int  kind = static_cast<int>(lat.bar_kind[b]);
    const bool broken
      = dyn.bar_states().kappa()[b] >= dyn.bar_states().eps_r()[b];
    const bool damaged
      = dyn.bar_states().kappa()[b] > dyn.bar_states().eps_p()[b];
    if (in_cut[b])
      broken_cut[kind] += broken;
    else
    {
      broken_outside += broken;
      damaged_outside += damaged;
      damaged_outside_kind[kind] += damaged;
    }
  }
  const auto   e          = dyn.energies();
  const double crack_area = W * t;
  std::printf("%zu steps of %.3g s, u = %.4g um; peak %.4g MPa "
              "(0.7 E eps_p = %.4g MPa), stress at the end %.3g MPa\n",
              steps,
              dt,
              u * 1e6,
              peak * 1e-6,
              weakening * E * eps_p0 * 1e-6,
              stress_end * 1e-6);
  std::printf("broken in the cut: %zu edges, %zu centre links, %zu "
              "diagonals; outside the cut: %zu broken, %zu damaged (%zu "
              "edges, %zu centre links, %zu diagonals)\n",
              broken_cut[0],
              broken_cut[1],
              broken_cut[2],
              broken_outside,
              damaged_outside,
              damaged_outside_kind[0],
              damaged_outside_kind[1],
              damaged_outside_kind[2]);
  std::printf("dissipated by the cut / (G_f W t) = %.5f (predicted %.5f); "
              "by the rest of the body / (G_f W t) = %.4f\n",
              w_cut / (G_f * crack_area),
              constitutive::fracture_area_coefficient * (2 + 4 * ad_over_al),
              w_rest / (G_f * crack_area));
  std::printf("W = %.6g J, U = %.3g, K = %.3g, D = %.4g, W_f = %.6g; "
              "balance error / W = %.3g\n",
              e.external_work,
              e.elastic,
              e.kinetic,
              e.damping,
              e.fracture,
              e.balance_error() / e.external_work);

  // The crack is the cut, all of it and nothing else.
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(broken_cut[k], n_cut[k]);
  EXPECT_EQ(broken_outside, 0u);
  EXPECT_LT(std::abs(stress_end), 1e-2 * peak);
  // Its energy: G_f times its area within 3 %, and so is everything the
  // body dissipated, the damage spread before the peak included.
  EXPECT_NEAR(w_cut / (G_f * crack_area), 1.0, 0.03);
  EXPECT_NEAR((w_cut + w_rest) / (G_f * crack_area), 1.0, 0.03);
  EXPECT_NEAR(e.balance_error(), 0.0, 1e-2 * e.external_work);
}
