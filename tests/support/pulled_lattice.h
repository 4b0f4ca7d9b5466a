// A small lattice pulled between clamped grips until bars damage and break,
// and bit-for-bit comparisons of what such runs leave behind: shared by the
// tests of the threaded step (tests/unit/threads_test.cc) and of the step
// shared among MPI ranks (tests/mpi/dynamics_ranks_test.cc).
#ifndef ldemfem_tests_pulled_lattice_h
#define ldemfem_tests_pulled_lattice_h

#include <ldemfem/lattice/lattice.h>
#include <ldemfem/loading/displacement_history.h>
#include <ldemfem/loading/grips.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace pulled_lattice
{
  using namespace ldemfem;
  using time_integration::DofKind;
  using time_integration::LatticeDynamics;

  constexpr double E = 75e9, nu = 0.25, rho = 2700, L = 0.005;

  inline lattice::ModuleGrid
  grid(unsigned int n)
  {
    return {n, n, 1, L};
  }

  /// Weak, scattered bars: eps_p in [0.5, 1.5] 1e-4, eps_r = 3 eps_p.
  inline void
  strengths(const lattice::Lattice &lat,
            std::vector<double>    &eps_p,
            std::vector<double>    &eps_r)
  {
    std::mt19937_64                        rng(42);
    std::uniform_real_distribution<double> u(0.5e-4, 1.5e-4);
    eps_p.resize(lat.n_bars());
    eps_r.resize(lat.n_bars());
    for (std::size_t b = 0; b < lat.n_bars(); ++b)
    {
      eps_p[b] = u(rng);
      eps_r[b] = 3 * eps_p[b];
    }
  }

  /// Everything a run leaves behind.
  struct Outcome
  {
    std::vector<double>         position, velocity, force, kappa;
    time_integration::Energies  energies;
    time_integration::BarCounts counts;
    std::vector<double>         stress;
    /// LatticeDynamics::platen_state() (rotating grips).
    std::vector<double> platens;
    /// The elastic, kinetic and fracture energies at every read (every 97
    /// steps and at the end), one after the other.
    std::vector<double> energy_history;
  };

  /**
   * How run() pulls a lattice, by named setters:
   * `Pull(800).threads(2).blocks(48).on(MPI_COMM_WORLD).frictionless()
   * .rotating().by_bar_list().deferred()`.
   */
  struct Pull
  {
    explicit Pull(const unsigned int n_steps)
      : n_steps(n_steps)
    {
    }
    /// @p n threads (per rank).
    Pull &
    threads(const unsigned int n)
    {
      n_threads = n;
      return *this;
    }
    /// Blocks of @p n nodes (0: the default size).
    Pull &
    blocks(const std::size_t n)
    {
      block_size = n;
      return *this;
    }
    /// Shared among the ranks of @p c (MPI_COMM_NULL: without MPI).
    Pull &
    on(const MPI_Comm c)
    {
      comm = c;
      return *this;
    }
    /// Frictionless grips (no lateral restraint) instead of clamped ones.
    Pull &
    frictionless()
    {
      restraint = loading::LateralRestraint::none;
      return *this;
    }
    /// Hinged platens that tilt.
    Pull &
    rotating()
    {
      tilting = true;
      return *this;
    }
    /// The bar forces by the bar list, not by rows of modules.
    Pull &
    by_bar_list()
    {
      structured = false;
      return *this;
    }
    /// By step_deferred() (the simulator's way: each second half kick done
    /// by the next step, or by complete_step() before the energies are
    /// read).
    Pull &
    deferred()
    {
      defer = true;
      return *this;
    }
    /// LatticeDynamics::request_energies() before every step after which
    /// the energies are read.
    Pull &
    requesting_energies()
    {
      request = true;
      return *this;
    }

    unsigned int              n_steps;
    unsigned int              n_threads  = 1;
    std::size_t               block_size = 0;
    MPI_Comm                  comm       = MPI_COMM_NULL;
    loading::LateralRestraint restraint = loading::LateralRestraint::both_faces;
    bool                      tilting   = false;
    bool                      structured = true;
    bool                      defer      = false;
    bool                      request    = false;
  };

  /// Pull @p lat between grips as @p how says: the bar forces by rows of
  /// modules where the lattice allows it; energies read every 97 steps.
  inline Outcome
  run(const lattice::Lattice &lat, const Pull &how)
  {
    const unsigned int  n_steps = how.n_steps;
    std::vector<double> eps_p, eps_r;
    strengths(lat, eps_p, eps_r);
    LatticeDynamics dyn(lat, E, eps_p, eps_r);
    if (!how.structured)
      dyn.use_structured_rows(false);
    dyn.set_n_threads(how.n_threads);
    if (how.block_size > 0)
      dyn.set_block_size(how.block_size);
    if (how.comm != MPI_COMM_NULL)
      dyn.set_communicator(how.comm);
    const auto   apply = how.tilting ? loading::apply_rotating_grips
                                     : loading::apply_fixed_grips;
    const auto   grips = apply(lat, 0.0, true, dyn, how.restraint);
    const double H     = lat.grid().n_y * L;
    const double dt    = 0.9 * 2.0 / dyn.max_frequency_bound();
    dyn.set_time_step(dt, 2 * 0.05 * M_PI * std::sqrt(E / rho) / (2 * H));
    // Fast enough to break bars within n_steps.
    const loading::DisplacementHistory history(4e-4 * H / (n_steps * dt),
                                               200 * dt);
    Outcome                            out;
    const auto                         read_energies = [&]()
    {
      dyn.complete_step();
      out.energies = dyn.energies();
      for (const double e :
           {out.energies.elastic, out.energies.kinetic, out.energies.fracture})
        out.energy_history.push_back(e);
    };
    for (unsigned int s = 1; s <= n_steps; ++s)
    {
      if (how.request && (s % 97 == 0 || s == n_steps))
        dyn.request_energies();
      if (how.defer)
        dyn.step_deferred(history.displacement(s * dt));
      else
        dyn.step(history.displacement(s * dt));
      out.stress.push_back(dyn.bar_force_sum(grips.lower, 1));
      if (s % 97 == 0)
        read_energies(); // interleaved calls change nothing
    }
    read_energies();
    out.counts = dyn.bar_counts();
    dyn.gather_state();
    out.position = dyn.position;
    out.velocity = dyn.velocity;
    out.force    = dyn.force;
    out.kappa    = dyn.bar_states().kappa();
    out.platens  = dyn.platen_state();
    return out;
  }

  /// Bit-for-bit equality of two arrays; reports the first difference.
  inline ::testing::AssertionResult
  identical(const std::vector<double> &a, const std::vector<double> &b)
  {
    if (a.size() != b.size())
      return ::testing::AssertionFailure() << "sizes differ";
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0)
        return ::testing::AssertionFailure()
               << "entry " << i << ": " << a[i] << " vs " << b[i]
               << " (difference " << a[i] - b[i] << ")";
    return ::testing::AssertionSuccess();
  }

  inline bool
  same_bits(const double a, const double b)
  {
    return std::memcmp(&a, &b, sizeof(double)) == 0;
  }

  /// The same state bit for bit (positions, velocities, forces, kappa,
  /// reaction history, platens) and the same bar counts.
  inline void
  expect_same_state_bits(const Outcome &a, const Outcome &b)
  {
    EXPECT_TRUE(identical(a.position, b.position)) << "positions";
    EXPECT_TRUE(identical(a.velocity, b.velocity)) << "velocities";
    EXPECT_TRUE(identical(a.force, b.force)) << "forces";
    EXPECT_TRUE(identical(a.kappa, b.kappa)) << "kappa";
    EXPECT_TRUE(identical(a.stress, b.stress)) << "reaction history";
    EXPECT_TRUE(identical(a.platens, b.platens)) << "platen states";
    EXPECT_EQ(a.counts.undamaged, b.counts.undamaged);
    EXPECT_EQ(a.counts.damaged, b.counts.damaged);
    EXPECT_EQ(a.counts.broken, b.counts.broken);
  }

  /// Same state bit for bit; the same energies bit for bit if
  /// @p same_partition, else (sums over other chunks) to round-off.
  inline void
  expect_identical(const Outcome &a,
                   const Outcome &b,
                   const bool     same_partition)
  {
    expect_same_state_bits(a, b);
    EXPECT_TRUE(same_bits(a.energies.external_work, b.energies.external_work));
    const double ea[] = {a.energies.elastic,
                         a.energies.kinetic,
                         a.energies.damping,
                         a.energies.fracture};
    const double eb[] = {b.energies.elastic,
                         b.energies.kinetic,
                         b.energies.damping,
                         b.energies.fracture};
    for (unsigned int i = 0; i < 4; ++i)
      if (same_partition)
        EXPECT_TRUE(same_bits(ea[i], eb[i])) << "energy " << i;
      else
        EXPECT_NEAR(ea[i], eb[i], 1e-12 * a.energies.external_work)
          << "energy " << i;
  }

} // namespace pulled_lattice

#endif
