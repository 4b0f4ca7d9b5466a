// Tests of the structured step (time_integration::StructuredRows,
// doc/performance.md "The structured step"): which lattices it takes, that
// its slot order is a permutation of each row's bars with every family a
// run of consecutive columns, and that runs into damage and breaking give
// bit for bit what the bar list gives (positions, velocities, forces,
// kappa, reaction history, energies, counts), on lattices whose rows span
// one, two and three segments of the row kernel, with and without platen
// links, with clamped, frictionless and rotating grips, and on two threads.
#include <ldemfem/time_integration/structured_rows.h>

#include "pulled_lattice.h"

using namespace pulled_lattice;
using time_integration::StructuredRows;

namespace
{
  lattice::Lattice
  make(const unsigned int nx,
       const unsigned int ny,
       const bool         platen_links = false,
       const unsigned int nz           = 1)
  {
    return lattice::Lattice({nx, ny, nz, L}, nu, rho, platen_links);
  }
} // namespace

TEST(StructuredRows, TakesFullSingleLayerLatticesOnly)
{
  EXPECT_NE(StructuredRows::build(make(5, 3)), nullptr);
  EXPECT_NE(StructuredRows::build(make(5, 3, true)), nullptr);
  EXPECT_NE(StructuredRows::build(make(1, 1)), nullptr);
  EXPECT_EQ(StructuredRows::build(make(5, 3, false, 2)), nullptr);
  // A module left out (a dog-bone's notch, say).
  std::vector<bool> present(15, true);
  present[7] = false;
  const lattice::Lattice masked({5, 3, 1, L}, nu, rho, false, present);
  EXPECT_EQ(StructuredRows::build(masked), nullptr);

  // The dynamics uses the rows where it can.
  const lattice::Lattice lat = make(4, 4), deep = make(3, 3, false, 2);
  std::vector<double>    eps_p, eps_r;
  strengths(lat, eps_p, eps_r);
  LatticeDynamics dyn(lat, E, eps_p, eps_r);
  EXPECT_TRUE(dyn.structured());
  EXPECT_EQ(dyn.bandwidth(), 3 * 4 + 2); // one row of nodes
  dyn.use_structured_rows(false);
  EXPECT_FALSE(dyn.structured());
  strengths(deep, eps_p, eps_r);
  EXPECT_FALSE(LatticeDynamics(deep, E, eps_p, eps_r).structured());
}

TEST(StructuredRows, SlotsPermuteEachRowIntoFamilyRuns)
{
  for (const auto [nx, ny] : {std::pair{1u, 1u}, {4u, 1u}, {3u, 5u}, {7u, 2u}})
  {
    const lattice::Lattice lat  = make(nx, ny, true);
    const auto             rows = StructuredRows::build(lat);
    ASSERT_NE(rows, nullptr);
    ASSERT_EQ(rows->n_rows(), ny + 1);
    EXPECT_EQ(rows->row_first_bar(rows->n_rows()), lat.n_module_bars());
    const std::size_t R = 3 * nx + 2;
    for (std::size_t row = 0; row < rows->n_rows(); ++row)
    {
      const std::size_t b0 = rows->row_first_bar(row),
                        b1 = rows->row_first_bar(row + 1);
      std::vector<bool> seen(b1 - b0, false);
      for (std::size_t b = b0; b < b1; ++b)
      {
        // The bar's smaller node is in the row.
        EXPECT_GE(lat.bar_nodes[2 * b], row * R);
        EXPECT_LT(lat.bar_nodes[2 * b], row * R + R);
        const std::size_t s = rows->slot(row, b);
        ASSERT_GE(s, b0);
        ASSERT_LT(s, b1);
        EXPECT_FALSE(seen[s - b0]);
        seen[s - b0] = true;
        EXPECT_EQ(rows->bar(row, s), b);
      }
      // The slots form at most 15 runs (one per family of the segment), each a
      // run of bars with the same vector, one module apart along x.
      const auto X = [&](const std::size_t b, const unsigned e)
      { return lat.reference_position.data() + 3 * lat.bar_nodes[2 * b + e]; };
      unsigned int runs = b1 > b0 ? 1 : 0;
      for (std::size_t s = b0; s + 1 < b1; ++s)
      {
        const std::size_t p = rows->bar(row, s), q = rows->bar(row, s + 1);
        bool next_column = std::abs(X(q, 0)[0] - X(p, 0)[0] - L) < 1e-12;
        for (unsigned int d = 0; d < 3; ++d)
          next_column
            = next_column
              && std::abs((X(p, 1)[d] - X(p, 0)[d]) - (X(q, 1)[d] - X(q, 0)[d]))
                   < 1e-12;
        runs += !next_column;
      }
      // (one segment of 64 columns: nx < 64)
      EXPECT_LE(runs, StructuredRows::n_families) << "row " << row;
    }
  }
}

namespace
{
  struct Case
  {
    unsigned int nx, ny;
    bool         platen_links;
  };

  class SameBitsAsTheBarList : public ::testing::TestWithParam<Case>
  {
  };

  /// The same state bit for bit; energies (summed over blocks, which
  /// differ) to round-off.
  void
  expect_same_state(const Outcome &a, const Outcome &b)
  {
    expect_same_state_bits(a, b);
    const double w = a.energies.external_work;
    EXPECT_NEAR(w, b.energies.external_work, 1e-13 * w);
    EXPECT_NEAR(a.energies.elastic, b.energies.elastic, 1e-13 * w);
    EXPECT_NEAR(a.energies.kinetic, b.energies.kinetic, 1e-13 * w);
    EXPECT_NEAR(a.energies.damping, b.energies.damping, 1e-13 * w);
    EXPECT_NEAR(a.energies.fracture, b.energies.fracture, 1e-13 * w);
  }
} // namespace

TEST_P(SameBitsAsTheBarList, IntoDamageAndBreaking)
{
  const Case             c = GetParam();
  const lattice::Lattice lat({c.nx, c.ny, 1, L}, nu, rho, c.platen_links);
  const unsigned int     n_steps  = 700;
  const Outcome          bar_list = run(lat, Pull(n_steps).by_bar_list());
  const Outcome          by_rows  = run(lat, Pull(n_steps));
  // The run must reach damage and breaking to test the law's path.
  EXPECT_GT(by_rows.counts.damaged + by_rows.counts.broken, 0u);
  EXPECT_GT(by_rows.counts.broken, 0u);
  // The same state as the bar list; the partitions differ (rows, chunks of
  // nodes), so the energies, summed per block, to round-off.
  expect_same_state(bar_list, by_rows);
  // Two threads and other blocks: the same bits as one thread.
  expect_same_state(by_rows, run(lat, Pull(n_steps).threads(2).blocks(1)));
  expect_identical(by_rows, run(lat, Pull(n_steps).threads(2)), true);
  // Frictionless grips, and rotating ones.
  expect_same_state(run(lat, Pull(n_steps).frictionless().by_bar_list()),
                    run(lat, Pull(n_steps).threads(2).frictionless()));
  expect_same_state(run(lat, Pull(n_steps).rotating().by_bar_list()),
                    run(lat, Pull(n_steps).threads(2).rotating()));
}

// The elastic energies summed by the row kernel on the steps that ask for
// them (LatticeDynamics::request_energies()): the same energies, bit for bit,
// as energies()'s own pass, at every read of a run into damage and breaking
// (softening bars stretched past their limit, first damages, broken bars in
// compression), on one to three threads, stepped whole or deferred, with
// clamped, frictionless and rotating grips; and the run itself unchanged.
TEST_P(SameBitsAsTheBarList, EnergiesSummedByTheRowKernel)
{
  const Case             c = GetParam();
  const lattice::Lattice lat({c.nx, c.ny, 1, L}, nu, rho, c.platen_links);
  const unsigned int     n_steps = 700;
  const auto             both    = [&](const Pull &how)
  {
    const Outcome own = run(lat, how);
    Pull          asking(how);
    const Outcome summed = run(lat, asking.requesting_energies());
    EXPECT_GT(summed.counts.broken, 0u);
    EXPECT_TRUE(identical(own.energy_history, summed.energy_history));
    expect_identical(own, summed, true);
  };
  both(Pull(n_steps));
  both(Pull(n_steps).threads(2));
  both(Pull(n_steps).threads(3).blocks(1).deferred());
  both(Pull(n_steps).threads(2).frictionless().deferred());
  both(Pull(n_steps).rotating());
}

INSTANTIATE_TEST_SUITE_P(
  Lattices,
  SameBitsAsTheBarList,
  ::testing::Values(Case{1, 1, false},
                    Case{1, 6, true},
                    Case{6, 1, false},
                    Case{5, 4, true},
                    Case{70, 3, true},   // two segments of 64 columns
                    Case{130, 2, false}, // three
                    Case{64, 3, false}), // W = 65: a one-column segment
  [](const ::testing::TestParamInfo<Case> &info)
  {
    return std::to_string(info.param.nx) + "x" + std::to_string(info.param.ny)
           + (info.param.platen_links ? "_platen_links" : "");
  });

// Damaged bars in tension and compression (kappa between eps_p and eps_r on
// a third of the bars, random velocities about a rest state, so that many
// damaged bars are in compression: the fast path's k e, the second pass of
// the row kernel), and undamaged ones crossing their limits: the same bits
// by rows as by the bar list, in plane strain (one dz per bar family) and
// with z free.
TEST(StructuredRows, DamagedBarsInCompression)
{
  const lattice::Lattice lat({70, 5, 1, L}, nu, rho, true);
  for (const bool plane_strain : {true, false})
  {
    std::vector<Outcome> outcomes;
    for (const bool by_rows : {false, true})
    {
      std::vector<double> eps_p, eps_r;
      strengths(lat, eps_p, eps_r);
      LatticeDynamics dyn(lat, E, eps_p, eps_r);
      dyn.use_structured_rows(by_rows);
      ASSERT_EQ(dyn.structured(), by_rows);
      std::mt19937_64                        rng(11);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (std::size_t b = 0; b < lat.n_bars(); ++b)
        if (u(rng) < 0.33)
          dyn.bar_states().set_kappa(b,
                                     eps_p[b] + u(rng) * (eps_r[b] - eps_p[b]));
      const auto grips
        = loading::apply_fixed_grips(lat, 0.0, plane_strain, dyn);
      for (std::size_t i = 0; i < dyn.velocity.size(); ++i)
        if (dyn.dof_kind(i) == DofKind::free)
          dyn.velocity[i] = 1e-3 * (2 * u(rng) - 1);
      dyn.update_forces();
      const double dt = 0.9 * 2.0 / dyn.max_frequency_bound();
      dyn.set_time_step(dt, 1e3);
      Outcome out;
      for (unsigned int s = 1; s <= 300; ++s)
      {
        // Pull, then push: most damaged bars end in compression.
        dyn.step((s < 150 ? 1.0 : -1.0) * 1e-5 * L * std::min(s, 300u - s));
        out.stress.push_back(dyn.bar_force_sum(grips.lower, 1));
      }
      out.energies = dyn.energies();
      out.counts   = dyn.bar_counts();
      out.position = dyn.position;
      out.velocity = dyn.velocity;
      out.force    = dyn.force;
      out.kappa    = dyn.bar_states().kappa();
      outcomes.push_back(out);
    }
    expect_same_state(outcomes[0], outcomes[1]);
    EXPECT_GT(outcomes[1].counts.damaged + outcomes[1].counts.broken,
              lat.n_bars() / 4);
    // z moved (or not).
    bool z_moved = false;
    for (std::size_t n = 0; n < lat.n_nodes(); ++n)
      z_moved = z_moved
                || outcomes[1].position[3 * n + 2]
                     != lat.reference_position[3 * n + 2];
    EXPECT_EQ(z_moved, !plane_strain);
  }
}
