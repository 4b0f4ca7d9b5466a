// Tests of the threaded lattice step (doc/performance.md): a small lattice
// loaded between clamped grips until bars damage and break gives bit-for-bit
// the same positions, velocities, forces, damage histories, energies and bar
// counts with 1, 2 and 3 threads and with any block size. Expected numbers:
// none but the run itself, plus the plain serial reference step of the
// library (time_integration::ReferenceStep: one loop over the bars in bar
// order, the bilinear law for every bar, as the first implementation of
// LatticeDynamics did), which the threaded step must reproduce bit for bit,
// because it sums every node's forces in bar order too.
#include <ldemfem/time_integration/reference_step.h>

#include <memory>

#include "pulled_lattice.h"

using namespace pulled_lattice;
using time_integration::ReferenceStep;

namespace
{
  /// A 12x12x1 lattice of weak bars between clamped grips, stepped by
  /// LatticeDynamics (@p n_threads, blocks of @p block_size nodes, 0: the
  /// default) and by the ReferenceStep side by side, pulled fast enough to
  /// break bars within @p n_steps.
  struct SerialComparison
  {
    SerialComparison(const bool                 platen_links,
                     const unsigned int         n_threads,
                     const std::size_t          block_size,
                     const unsigned int         n_steps,
                     const lattice::ModuleGrid &modules      = grid(12),
                     const bool                 plane_strain = true)
      : lat(modules, nu, rho, platen_links)
    {
      strengths(lat, eps_p, eps_r);
      dyn = std::make_unique<LatticeDynamics>(lat, E, eps_p, eps_r);
      dyn->set_n_threads(n_threads);
      if (block_size > 0)
        dyn->set_block_size(block_size);
      loading::apply_fixed_grips(lat, 0.0, plane_strain, *dyn);
      ref            = std::make_unique<ReferenceStep>(lat, *dyn);
      const double H = modules.n_y * L;
      dt             = 0.9 * 2.0 / dyn->max_frequency_bound();
      c              = 2 * 0.05 * M_PI * std::sqrt(E / rho) / (2 * H);
      dyn->set_time_step(dt, c);
      history = std::make_unique<loading::DisplacementHistory>(
        4e-4 * H / (n_steps * dt), 200 * dt);
    }

    /// The grips' displacement at the end of step @p s [m].
    double
    displacement(const unsigned int s) const
    {
      return history->displacement(s * dt);
    }

    /// Step the reference to the end of step @p s.
    void
    step_reference(const unsigned int s)
    {
      ref->step(dt, c, displacement(s));
    }

    lattice::Lattice                              lat;
    std::vector<double>                           eps_p, eps_r;
    std::unique_ptr<LatticeDynamics>              dyn;
    std::unique_ptr<ReferenceStep>                ref;
    double                                        dt = 0, c = 0;
    std::unique_ptr<loading::DisplacementHistory> history;
  };
} // namespace

class Threads : public ::testing::TestWithParam<bool>
{
};

TEST_P(Threads, SameBitsForAnyNumberOfThreadsAndBlocks)
{
  const lattice::Lattice lat(grid(12), nu, rho, GetParam());
  const unsigned int     n_steps = 800;
  const Outcome          one     = run(lat, Pull(n_steps));
  std::cout << "12x12x1" << (GetParam() ? " with platen links" : "") << ", "
            << n_steps << " steps: " << one.counts.damaged << " damaged, "
            << one.counts.broken << " broken of " << lat.n_bars()
            << " bars; energy balance error "
            << one.energies.balance_error() / one.energies.external_work
            << " of the work\n";
  // The run must exercise the law: softening and broken bars.
  EXPECT_GT(one.counts.damaged, 10u);
  EXPECT_GT(one.counts.broken, 10u);

  // Energies are sums over chunks of nodes, so they are compared bit for
  // bit only between runs with the same partition.
  for (const std::size_t block : {std::size_t(0), std::size_t(48)})
  {
    const Outcome serial
      = block == 0 ? one : run(lat, Pull(n_steps).blocks(block));
    if (block != 0)
    {
      SCOPED_TRACE("1 thread, block size " + std::to_string(block));
      expect_identical(one, serial, false);
    }
    for (const unsigned int n_threads : {2u, 3u})
    {
      SCOPED_TRACE(std::to_string(n_threads) + " threads, block size "
                   + std::to_string(block));
      expect_identical(serial,
                       run(lat, Pull(n_steps).threads(n_threads).blocks(block)),
                       true);
    }
  }
  // Rotating grips: the platens' moments in the grips' node order.
  const Outcome tilting = run(lat, Pull(n_steps).rotating());
  EXPECT_NE(tilting.platens[0], 0.0);
  for (const unsigned int n_threads : {2u, 3u})
  {
    SCOPED_TRACE(std::to_string(n_threads) + " threads, rotating grips");
    expect_identical(tilting,
                     run(lat, Pull(n_steps).threads(n_threads).rotating()),
                     true);
  }
  // The second half kicks deferred to the next step (the simulator's way),
  // energies and damping included, on 1 to 3 threads, by rows and by the
  // bar list, with clamped and with rotating grips.
  for (const unsigned int n_threads : {1u, 2u, 3u})
  {
    SCOPED_TRACE(std::to_string(n_threads) + " threads, deferred kicks");
    expect_identical(one,
                     run(lat, Pull(n_steps).threads(n_threads).deferred()),
                     true);
    expect_identical(
      tilting,
      run(lat, Pull(n_steps).threads(n_threads).rotating().deferred()),
      true);
  }
  const Outcome list = run(lat, Pull(n_steps).threads(2).by_bar_list());
  expect_identical(list,
                   run(lat, Pull(n_steps).threads(2).by_bar_list().deferred()),
                   true);
}

// Two layers of modules, not in plane strain: every DOF of the inner
// nodes free, by the bar list; the kicks' 1/m computed per chunk in cache.
TEST_P(Threads, ReproducesThePlainSerialLoopInTwoLayers)
{
  const unsigned int n_steps = 400;
  SerialComparison   run(GetParam(), 2, 0, n_steps, {4, 40, 2, L}, false);
  LatticeDynamics   &dyn = *run.dyn;
  ASSERT_FALSE(dyn.structured());
  for (unsigned int s = 1; s <= n_steps; ++s)
  {
    dyn.step_deferred(run.displacement(s));
    run.step_reference(s);
  }
  dyn.complete_step();
  EXPECT_TRUE(identical(dyn.position, run.ref->x)) << "positions";
  EXPECT_TRUE(identical(dyn.velocity, run.ref->v)) << "velocities";
  EXPECT_TRUE(identical(dyn.force, run.ref->f)) << "forces";
  EXPECT_GT(dyn.bar_counts().damaged, 10u);
}

TEST_P(Threads, DeferredSecondKickIsTheSameStep)
{
  const unsigned int   n_steps = 600;
  SerialComparison     run(GetParam(), 2, 0, n_steps);
  LatticeDynamics     &dyn = *run.dyn;
  const ReferenceStep &ref = *run.ref;
  for (unsigned int s = 1; s <= n_steps; ++s)
  {
    dyn.step_deferred(run.displacement(s));
    run.step_reference(s);
    ASSERT_FALSE(dyn.step_completed());
    // While the kick is pending: the step's positions and forces, and the
    // velocities after its first half kick.
    if (s % 50 == 0 || s == 1)
    {
      SCOPED_TRACE("step " + std::to_string(s));
      ASSERT_TRUE(identical(dyn.position, ref.x)) << "positions";
      ASSERT_TRUE(identical(dyn.force, ref.f)) << "forces";
      ASSERT_TRUE(identical(dyn.velocity, ref.v_half)) << "velocities";
    }
  }
  EXPECT_THROW(dyn.energies(), std::logic_error);
  EXPECT_THROW(dyn.scalar_state(), std::logic_error);
  dyn.complete_step();
  EXPECT_TRUE(dyn.step_completed());
  EXPECT_TRUE(identical(dyn.velocity, ref.v)) << "velocities";
  EXPECT_TRUE(identical(dyn.position, ref.x)) << "positions";
  dyn.complete_step(); // nothing left to do
  EXPECT_TRUE(identical(dyn.velocity, ref.v)) << "velocities";
  EXPECT_GT(dyn.bar_counts().broken, 10u);

  // Changing the model completes the step first.
  dyn.step_deferred(run.displacement(n_steps + 1));
  run.step_reference(n_steps + 1);
  dyn.update_forces();
  EXPECT_TRUE(dyn.step_completed());
  EXPECT_TRUE(identical(dyn.velocity, ref.v)) << "velocities";
}

TEST_P(Threads, ReproducesThePlainSerialLoop)
{
  const unsigned int   n_steps = 800;
  SerialComparison     run(GetParam(), 3, 48, n_steps);
  LatticeDynamics     &dyn   = *run.dyn;
  const ReferenceStep &ref   = *run.ref;
  const auto          &lat   = run.lat;
  const auto          &eps_p = run.eps_p;
  const auto          &eps_r = run.eps_r;
  ASSERT_GT(dyn.n_blocks(), 3u);
  EXPECT_EQ(dyn.n_unsorted_bars(), GetParam() ? 24u : 0u);
  for (unsigned int s = 1; s <= n_steps; ++s)
  {
    dyn.step(run.displacement(s));
    run.step_reference(s);
  }
  EXPECT_TRUE(identical(dyn.position, ref.x)) << "positions";
  EXPECT_TRUE(identical(dyn.velocity, ref.v)) << "velocities";
  EXPECT_TRUE(identical(dyn.force, ref.f)) << "forces";
  // kappa: the reference also records strains below eps_p; damage agrees.
  std::size_t damaged = 0, broken = 0;
  for (std::size_t b = 0; b < lat.n_bars(); ++b)
  {
    if (ref.kappa[b] > eps_p[b])
    {
      ++damaged;
      EXPECT_TRUE(same_bits(dyn.bar_states().kappa()[b], ref.kappa[b]))
        << "bar " << b;
    }
    else
      EXPECT_LE(dyn.bar_states().kappa()[b], eps_p[b]) << "bar " << b;
    broken += ref.kappa[b] >= eps_r[b];
  }
  EXPECT_EQ(dyn.bar_counts().damaged + dyn.bar_counts().broken, damaged);
  EXPECT_EQ(dyn.bar_counts().broken, broken);
  EXPECT_GT(broken, 10u);
}

INSTANTIATE_TEST_SUITE_P(PlatenLinks,
                         Threads,
                         ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool> &info) {
                           return info.param ? "with_platen_links"
                                             : "module_lattice";
                         });
