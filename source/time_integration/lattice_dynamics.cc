#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ldemfem
{
  namespace time_integration
  {
    LatticeDynamics::LatticeDynamics(const lattice::Lattice &lattice_,
                                     const double            youngs_modulus,
                                     std::vector<double>     eps_p_,
                                     std::vector<double>     eps_r_)
      : lattice(lattice_)
      , position(lattice_.reference_position)
      , velocity(lattice_.n_dofs(), 0.0)
      , force(lattice_.n_dofs(), 0.0)
      , mass(lattice_.mass)
      , stiffness(lattice_.n_bars())
      , eps_p(std::move(eps_p_))
      , eps_r(std::move(eps_r_))
      , kappa(lattice_.n_bars(), 0.0)
      , kinds(lattice_.n_dofs(), DofKind::free)
      , inverse_mass(lattice_.n_dofs())
    {
      if (eps_p.size() != lattice.n_bars() || eps_r.size() != lattice.n_bars())
        throw std::invalid_argument("one eps_p and one eps_r per bar needed");
      for (std::size_t b = 0; b < lattice.n_bars(); ++b)
        stiffness[b] =
          youngs_modulus * lattice.area[b] / lattice.rest_length[b];
      for (std::size_t n = 0; n < lattice.n_nodes(); ++n)
        for (unsigned int d = 0; d < 3; ++d)
          inverse_mass[3 * n + d] = 1.0 / mass[n];
      update_forces();
    }

    void
    LatticeDynamics::scale_masses(const std::vector<double> &node_scale)
    {
      if (node_scale.size() != mass.size())
        throw std::invalid_argument("one mass scale per node needed");
      for (std::size_t n = 0; n < mass.size(); ++n)
        {
          if (!(node_scale[n] > 0.0))
            throw std::invalid_argument("mass scales must be positive");
          mass[n] = lattice.mass[n] * node_scale[n];
          for (unsigned int d = 0; d < 3; ++d)
            if (kinds[3 * n + d] == DofKind::free)
              inverse_mass[3 * n + d] = 1.0 / mass[n];
        }
    }

    void
    LatticeDynamics::set_dof_kind(const std::uint32_t node,
                                  const unsigned int  component,
                                  const DofKind       kind)
    {
      const std::size_t dof = 3 * std::size_t(node) + component;
      kinds[dof]            = kind;
      inverse_mass[dof] = kind == DofKind::free ? 1.0 / mass[node] : 0;
      if (kind != DofKind::free)
        velocity[dof] = 0.0;
      driven_dofs_valid = false;
    }

    void
    LatticeDynamics::collect_driven_dofs()
    {
      driven_dofs.clear();
      for (std::size_t i = 0; i < kinds.size(); ++i)
        if (kinds[i] == DofKind::driven)
          driven_dofs.push_back(i);
      driven_force_before.resize(driven_dofs.size());
      driven_dofs_valid = true;
    }

    double
    LatticeDynamics::max_frequency_bound() const
    {
      std::vector<double> row(lattice.n_dofs(), 0.0);
      for (std::size_t b = 0; b < lattice.n_bars(); ++b)
        {
          const std::uint32_t a = lattice.bar_nodes[2 * b];
          const std::uint32_t c = lattice.bar_nodes[2 * b + 1];
          double              n[3], sum = 0.0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              n[d] = std::abs(lattice.reference_position[3 * c + d] -
                              lattice.reference_position[3 * a + d]) /
                     lattice.rest_length[b];
              sum += n[d];
            }
          for (unsigned int d = 0; d < 3; ++d)
            {
              const double r = 2.0 * stiffness[b] * n[d] * sum;
              row[3 * a + d] += r;
              row[3 * c + d] += r;
            }
        }
      double w2 = 0.0;
      for (std::size_t i = 0; i < row.size(); ++i)
        if (kinds[i] == DofKind::free)
          w2 = std::max(w2, row[i] / mass[i / 3]);
      return std::sqrt(w2);
    }

    void
    LatticeDynamics::set_time_step(const double time_step, const double damping)
    {
      if (!(time_step > 0.0) || !(damping >= 0.0))
        throw std::invalid_argument("time step must be positive and damping "
                                    "non-negative");
      dt            = time_step;
      damping_coeff = damping;
    }

    void
    LatticeDynamics::update_forces()
    {
      std::fill(force.begin(), force.end(), 0.0);
      const std::size_t    n_bars = lattice.n_bars();
      const std::uint32_t *ends   = lattice.bar_nodes.data();
      const double        *x      = position.data();
      double              *f      = force.data();
      double               energy = 0.0;
      std::size_t          n_damaged = 0, n_broken = 0;
      for (std::size_t b = 0; b < n_bars; ++b)
        {
          const std::size_t a = 3 * std::size_t(ends[2 * b]);
          const std::size_t c = 3 * std::size_t(ends[2 * b + 1]);
          const double      dx = x[c] - x[a], dy = x[c + 1] - x[a + 1],
                       dz = x[c + 2] - x[a + 2];
          const double l      = std::sqrt(dx * dx + dy * dy + dz * dz);
          const double l0     = lattice.rest_length[b];
          const double strain = (l - l0) / l0;
          const double s =
            constitutive::secant_factor(strain, kappa[b], eps_p[b], eps_r[b]);
          const double elongation = l - l0;
          const double tension    = stiffness[b] * s * elongation;
          energy += 0.5 * tension * elongation;
          n_damaged += kappa[b] > eps_p[b];
          n_broken += kappa[b] >= eps_r[b];
          const double g = tension / l;
          f[a] += g * dx;
          f[a + 1] += g * dy;
          f[a + 2] += g * dz;
          f[c] -= g * dx;
          f[c + 1] -= g * dy;
          f[c + 2] -= g * dz;
        }
      elastic_energy   = energy;
      counts.broken    = n_broken;
      counts.damaged   = n_damaged - n_broken;
      counts.undamaged = n_bars - n_damaged;
    }

    void
    LatticeDynamics::step(const double next_displacement)
    {
      if (!driven_dofs_valid)
        collect_driven_dofs();
      const std::size_t n  = position.size();
      const double      h  = 0.5 * dt;
      const double      c  = damping_coeff;
      double           *x  = position.data();
      double           *v  = velocity.data();
      double           *f  = force.data();
      const double     *im = inverse_mass.data();
      const double     *m  = mass.data();

      // Half kick with explicit damping, then drift.
      double damping_power = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        {
          damping_power += c * m[i / 3] * v[i] * v[i];
          v[i] += h * (f[i] * im[i] - c * v[i]);
          x[i] += dt * v[i];
        }
      const double du = next_displacement - displacement;
      for (std::size_t k = 0; k < driven_dofs.size(); ++k)
        {
          const std::size_t i    = driven_dofs[k];
          driven_force_before[k] = f[i];
          x[i] = lattice.reference_position[i] + next_displacement;
        }

      update_forces();

      // External work of the grips: the grip force is minus the bar force.
      double dw = 0.0;
      for (std::size_t k = 0; k < driven_dofs.size(); ++k)
        dw -= 0.5 * (driven_force_before[k] + f[driven_dofs[k]]) * du;

      // Second half kick with implicit damping.
      const double implicit = 1.0 / (1.0 + h * c);
      for (std::size_t i = 0; i < n; ++i)
        {
          v[i] = (v[i] + h * f[i] * im[i]) * implicit;
          damping_power += c * m[i / 3] * v[i] * v[i];
        }
      work.external_work += dw;
      work.damping += h * damping_power;
      displacement = next_displacement;
      current_time += dt;
    }

    double
    LatticeDynamics::bar_force_sum(const std::vector<std::uint32_t> &nodes,
                                   const unsigned int                axis) const
    {
      double sum = 0.0;
      for (const std::uint32_t node : nodes)
        sum += force[3 * std::size_t(node) + axis];
      return sum;
    }

    Energies
    LatticeDynamics::energies() const
    {
      Energies e = work;
      e.elastic  = elastic_energy;
      e.kinetic  = 0.0;
      for (std::size_t i = 0; i < velocity.size(); ++i)
        e.kinetic += 0.5 * mass[i / 3] * velocity[i] * velocity[i];
      e.fracture = 0.0;
      for (std::size_t b = 0; b < lattice.n_bars(); ++b)
        e.fracture += constitutive::dissipated_energy(stiffness[b] *
                                                        lattice.rest_length[b],
                                                      lattice.rest_length[b],
                                                      kappa[b],
                                                      eps_p[b],
                                                      eps_r[b]);
      return e;
    }
  } // namespace time_integration
} // namespace ldemfem
