// The lattice model the step benchmarks time (doc/performance.md): an
// N x N x 1 module lattice (no platen links: the same bars as
// benchmarks/lammps/gen_lattice.py) held by clamped grips in plane strain,
// with small random velocities (1 mm/s, like the LAMMPS input) and a
// fraction of its bars damaged beforehand (kappa between eps_p and eps_r,
// so they run on their secant). The grips are held still (at
// grip_displacement), as nothing is pulled in the LAMMPS input: pulled at
// the simulator's 0.05 m/s, a 100x100x1 lattice is strained past eps_p
// within the 10^3-10^4 steps a benchmark times, and its "elastic" case
// would time a lattice being damaged (4.9k bars, 3 %, after 0.4 s of
// timing; 10k after 1.5 s). Used by step_benchmark.cc and
// mpi_step_benchmark.cc, which refuse a result if the number of damaged
// bars changed while they timed.
#ifndef ldemfem_benchmarks_benchmark_model_h
#define ldemfem_benchmarks_benchmark_model_h

#include <ldemfem/lattice/lattice.h>
#include <ldemfem/loading/grips.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <cmath>
#include <random>
#include <vector>

namespace benchmark_model
{
  using namespace ldemfem;

  constexpr double E = 75e9, nu = 0.25, rho = 2700, L = 0.005;

  /// A lattice and its dynamics, ready to step.
  struct Model
  {
    Model(const unsigned int n, const double damaged_fraction)
      : lattice(make_grid(n), nu, rho)
      , dynamics(lattice, E, eps(1.0), eps(3.0))
    {
      // Damage a random fraction of the bars (between eps_p and eps_r).
      std::mt19937_64                        rng(7);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (std::size_t b = 0; b < lattice.n_bars(); ++b)
        if (u(rng) < damaged_fraction)
        {
          time_integration::BarStates &bars = dynamics.bar_states();
          bars.set_kappa(b,
                         bars.eps_p()[b]
                           + (0.05 + 0.9 * u(rng))
                               * (bars.eps_r()[b] - bars.eps_p()[b]));
        }
      loading::apply_fixed_grips(lattice, 0.0, true, dynamics);
      for (std::size_t i = 0; i < dynamics.velocity.size(); ++i)
        if (dynamics.dof_kind(i) == time_integration::DofKind::free)
          dynamics.velocity[i] = 1e-3 * (2 * u(rng) - 1);
      dynamics.update_forces();
      const double H = n * L;
      dt             = 0.9 * 2.0 / dynamics.max_frequency_bound();
      dynamics.set_time_step(dt,
                             2 * 0.05 * M_PI * std::sqrt(E / rho) / (2 * H));
    }

    static lattice::ModuleGrid
    make_grid(const unsigned int n)
    {
      return {n, n, 1, L};
    }

    /// eps_p scattered in [0.5, 1.5] 1e-4, times @p factor.
    std::vector<double>
    eps(const double factor) const
    {
      std::mt19937_64                        rng(3);
      std::uniform_real_distribution<double> u(0.5e-4, 1.5e-4);
      std::vector<double>                    e(lattice.n_bars());
      for (double &x : e)
        x = factor * u(rng);
      return e;
    }

    /// The grips' displacement at every step (m): held still.
    static constexpr double grip_displacement = 0.0;

    /// Bars damaged or broken (BarCounts of the last step).
    std::size_t
    n_damaged() const
    {
      return dynamics.bar_counts().damaged + dynamics.bar_counts().broken;
    }

    lattice::Lattice                  lattice;
    time_integration::LatticeDynamics dynamics;
    double                            dt = 0;
  };

} // namespace benchmark_model

#endif
