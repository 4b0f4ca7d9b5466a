// Tests of the threaded lattice step (doc/performance.md): a small lattice
// loaded between clamped grips until bars damage and break gives bit-for-bit
// the same positions, velocities, forces, damage histories, energies and bar
// counts with 1, 2 and 3 threads and with any block size. Expected numbers:
// none but the run itself, plus a plain serial reference written here (one
// loop over the bars in bar order, the bilinear law for every bar, as the
// first implementation of LatticeDynamics did), which the threaded step
// must reproduce bit for bit, because it sums every node's forces in bar
// order too.
#include <ldemfem/constitutive/bilinear_law.h>

#include <memory>

#include "pulled_lattice.h"

using namespace pulled_lattice;

namespace
{
  /**
   * The plain serial step: every bar through the bilinear law in bar order,
   * forces added to both nodes as the loop goes.
   */
  struct Reference
  {
    Reference(const lattice::Lattice &lat, const LatticeDynamics &dyn)
      : lat(lat)
      , x(lat.reference_position)
      , v(lat.n_dofs(), 0.0)
      , f(lat.n_dofs(), 0.0)
      , im(lat.n_dofs(), 0.0)
      , kappa(lat.n_bars(), 0.0)
      , k(dyn.bar_states().stiffness())
      , eps_p(dyn.bar_states().eps_p())
      , eps_r(dyn.bar_states().eps_r())
    {
      for (std::size_t i = 0; i < im.size(); ++i)
        if (dyn.dof_kind(i) == DofKind::free)
          im[i] = 1.0 / lat.mass[i / 3];
        else if (dyn.dof_kind(i) == DofKind::driven)
          driven.push_back(i);
      forces();
    }

    void
    forces()
    {
      std::fill(f.begin(), f.end(), 0.0);
      for (std::size_t b = 0; b < lat.n_bars(); ++b)
      {
        const std::size_t a  = 3 * std::size_t(lat.bar_nodes[2 * b]);
        const std::size_t c  = 3 * std::size_t(lat.bar_nodes[2 * b + 1]);
        const double      dx = x[c] - x[a], dy = x[c + 1] - x[a + 1],
                     dz = x[c + 2] - x[a + 2];
        const double l  = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double l0 = lat.rest_length(b);
        const double s  = constitutive::secant_factor((l - l0) / l0,
                                                     kappa[b],
                                                     eps_p[b],
                                                     eps_r[b]);
        const double g  = k[b] * s * (l - l0) / l;
        f[a] += g * dx;
        f[a + 1] += g * dy;
        f[a + 2] += g * dz;
        f[c] -= g * dx;
        f[c + 1] -= g * dy;
        f[c + 2] -= g * dz;
      }
    }

    void
    step(const double dt, const double c, const double u)
    {
      const double h = 0.5 * dt;
      for (std::size_t i = 0; i < x.size(); ++i)
      {
        v[i] += h * (f[i] * im[i] - c * v[i]);
        x[i] += dt * v[i];
      }
      v_half = v;
      for (const std::size_t i : driven)
        x[i] = lat.reference_position[i] + u;
      forces();
      const double implicit = 1.0 / (1.0 + h * c);
      for (std::size_t i = 0; i < x.size(); ++i)
        v[i] = (v[i] + h * f[i] * im[i]) * implicit;
    }

    const lattice::Lattice &lat;
    std::vector<double>     x, v, f, im, kappa, k, eps_p, eps_r;
    /// The velocities after the last step's first half kick.
    std::vector<double>      v_half;
    std::vector<std::size_t> driven;
  };

  /// A 12x12x1 lattice of weak bars between clamped grips, stepped by
  /// LatticeDynamics (@p n_threads, blocks of @p block_size nodes, 0: the
  /// default) and by the Reference side by side, pulled fast enough to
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
      ref            = std::make_unique<Reference>(lat, *dyn);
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
    std::unique_ptr<Reference>                    ref;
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
  const unsigned int n_steps = 600;
  SerialComparison   run(GetParam(), 2, 0, n_steps);
  LatticeDynamics   &dyn = *run.dyn;
  const Reference   &ref = *run.ref;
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
  const unsigned int n_steps = 800;
  SerialComparison   run(GetParam(), 3, 48, n_steps);
  LatticeDynamics   &dyn   = *run.dyn;
  const Reference   &ref   = *run.ref;
  const auto        &lat   = run.lat;
  const auto        &eps_p = run.eps_p;
  const auto        &eps_r = run.eps_r;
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
