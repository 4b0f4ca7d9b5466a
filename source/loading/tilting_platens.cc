#include <ldemfem/loading/tilting_platens.h>
#include <ldemfem/time_integration/velocity_verlet.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace loading
  {
    const TiltingPlaten &
    TiltingPlatens::add(const std::vector<double>        &reference_position,
                        const std::vector<double>        &mass,
                        const std::vector<std::uint32_t> &nodes,
                        const double                      hinge_x,
                        const double                      hinge_y,
                        const bool                        pulled,
                        const bool                        carries_x)
    {
      TiltingPlaten p;
      p.nodes = nodes;
      std::sort(p.nodes.begin(), p.nodes.end());
      p.nodes.erase(std::unique(p.nodes.begin(), p.nodes.end()), p.nodes.end());
      p.pulled = pulled;
      for (const std::uint32_t n : p.nodes)
      {
        const double *X  = reference_position.data() + 3 * std::size_t(n);
        const double  ry = X[0] - hinge_x;
        const double  rx = carries_x ? -(X[1] - hinge_y) : 0.0;
        p.lever_y.push_back(ry);
        p.inertia += mass[n] * (ry * ry + rx * rx);
        // On the hinge's line x does not move: it keeps its kind.
        if (rx != 0.0)
        {
          p.x_nodes.push_back(n);
          p.lever_x.push_back(rx);
        }
      }
      if (!(p.inertia > 0.0))
        throw std::invalid_argument(
          "a tilting platen needs gripped nodes with mass off its hinge "
          "(moment of inertia "
          + std::to_string(p.inertia) + " kg m^2)");
      platens.push_back(std::move(p));
      return platens.back();
    }

    void
    TiltingPlatens::first_half_kick(const double h,
                                    const double dt,
                                    const double c,
                                    double      &damping)
    {
      time_integration::velocity_verlet::platens_first_half_kick(
        platens, h, c, dt, damping);
    }

    void
    TiltingPlatens::second_half_kick(const double h,
                                     const double c,
                                     double      &damping)
    {
      time_integration::velocity_verlet::platens_second_half_kick(platens,
                                                                  h,
                                                                  c,
                                                                  damping);
    }

    void
    TiltingPlatens::add_kinetic_energy(double &kinetic) const
    {
      for (const TiltingPlaten &p : platens)
        kinetic += 0.5 * p.inertia * p.spin * p.spin;
    }

    double
    TiltingPlatens::frequency_bound(const std::vector<double> &row,
                                    double                     w2) const
    {
      // A platen's row, with its rotation scaled by its largest lever R so
      // that the free rows gain no more than they already count:
      // omega^2 <= R sum_d |r_d| row_d / J over the platen's DOFs d.
      for (const TiltingPlaten &p : platens)
      {
        double     R = 0.0, sum = 0.0;
        const auto add = [&](const std::vector<std::uint32_t> &nodes,
                             const std::vector<double>        &levers,
                             const unsigned int                d)
        {
          for (std::size_t i = 0; i < nodes.size(); ++i)
          {
            R = std::max(R, std::abs(levers[i]));
            sum += std::abs(levers[i]) * row[3 * std::size_t(nodes[i]) + d];
          }
        };
        add(p.nodes, p.lever_y, 1);
        add(p.x_nodes, p.lever_x, 0);
        w2 = std::max(w2, R * sum / p.inertia);
      }
      return w2;
    }

    std::vector<double>
    TiltingPlatens::state() const
    {
      std::vector<double> state;
      for (const TiltingPlaten &p : platens)
        state.insert(state.end(), {p.rotation, p.spin, p.moment});
      return state;
    }

    void
    TiltingPlatens::set_state(const std::vector<double> &state)
    {
      if (state.size() != 3 * platens.size())
        throw std::invalid_argument(
          "the platen state has " + std::to_string(state.size())
          + " values, expected " + std::to_string(3 * platens.size()));
      for (std::size_t p = 0; p < platens.size(); ++p)
      {
        platens[p].rotation = state[3 * p];
        platens[p].spin     = state[3 * p + 1];
        platens[p].moment   = state[3 * p + 2];
      }
    }
  } // namespace loading
} // namespace ldemfem
