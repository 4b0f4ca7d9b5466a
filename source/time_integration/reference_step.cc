#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/time_integration/lattice_dynamics.h>
#include <ldemfem/time_integration/reference_step.h>
#include <ldemfem/time_integration/velocity_verlet.h>

#include <algorithm>
#include <cmath>

namespace ldemfem
{
  namespace time_integration
  {
    ReferenceStep::ReferenceStep(const lattice::Lattice &lat,
                                 const LatticeDynamics  &dynamics)
      : x(lat.reference_position)
      , v(lat.n_dofs(), 0.0)
      , f(lat.n_dofs(), 0.0)
      , kappa(lat.n_bars(), 0.0)
      , lattice(lat)
      , inverse_mass(lat.n_dofs(), 0.0)
      , dof_mass(lat.n_dofs(), 0.0)
      , stiffness(dynamics.bar_states().stiffness())
      , eps_p(dynamics.bar_states().eps_p())
      , eps_r(dynamics.bar_states().eps_r())
    {
      for (std::size_t i = 0; i < inverse_mass.size(); ++i)
        dof_mass[i] = lat.mass[i / 3];
      for (std::size_t i = 0; i < inverse_mass.size(); ++i)
        if (dynamics.dof_kind(i) == DofKind::free)
          inverse_mass[i] = 1.0 / lat.mass[i / 3];
        else if (dynamics.dof_kind(i) == DofKind::driven)
          driven.push_back(i);
      forces();
    }

    void
    ReferenceStep::forces()
    {
      std::fill(f.begin(), f.end(), 0.0);
      for (std::size_t b = 0; b < lattice.n_bars(); ++b)
      {
        const std::size_t a  = 3 * std::size_t(lattice.bar_nodes[2 * b]);
        const std::size_t c  = 3 * std::size_t(lattice.bar_nodes[2 * b + 1]);
        const double      dx = x[c] - x[a], dy = x[c + 1] - x[a + 1],
                     dz = x[c + 2] - x[a + 2];
        const double l  = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double l0 = lattice.rest_length(b);
        const double s  = constitutive::secant_factor((l - l0) / l0,
                                                     kappa[b],
                                                     eps_p[b],
                                                     eps_r[b]);
        const double g  = stiffness[b] * s * (l - l0) / l;
        f[a] += g * dx;
        f[a + 1] += g * dy;
        f[a + 2] += g * dz;
        f[c] -= g * dx;
        f[c + 1] -= g * dy;
        f[c + 2] -= g * dz;
      }
    }

    void
    ReferenceStep::step(const double dt, const double c, const double u)
    {
      const double h       = 0.5 * dt;
      double       damping = 0.0; // not kept
      velocity_verlet::first_half_kick_drift(x.size(),
                                             x.data(),
                                             v.data(),
                                             f.data(),
                                             inverse_mass.data(),
                                             dof_mass.data(),
                                             h,
                                             c,
                                             dt,
                                             damping);
      v_half = v;
      for (const std::size_t i : driven)
        x[i] = lattice.reference_position[i] + u;
      forces();
      velocity_verlet::second_half_kick(x.size(),
                                        v.data(),
                                        f.data(),
                                        inverse_mass.data(),
                                        dof_mass.data(),
                                        h,
                                        c,
                                        velocity_verlet::implicit_factor(h, c),
                                        damping);
    }
  } // namespace time_integration
} // namespace ldemfem
