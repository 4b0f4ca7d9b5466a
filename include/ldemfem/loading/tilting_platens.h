#ifndef ldemfem_loading_tilting_platens_h
#define ldemfem_loading_tilting_platens_h

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ldemfem
{
  namespace loading
  {
    /// A rigid platen that tilts about z on a hinge (TiltingPlatens::add()).
    struct TiltingPlaten
    {
      /// Gripped nodes, in increasing order, and the levers r [m] of their y
      /// DOFs.
      std::vector<std::uint32_t> nodes;
      /// See #nodes.
      std::vector<double> lever_y;
      /// The nodes whose x the platen moves (it carries x and they are off
      /// the hinge's line), in increasing order, and their levers.
      std::vector<std::uint32_t> x_nodes;
      /// See #x_nodes.
      std::vector<double> lever_x;
      /// \f$J = \sum m_d r_d^2\f$ [kg m^2].
      double inertia = 0.0;
      /// Moved by the grip's U (a = 1) or hinged at rest (a = 0).
      bool pulled = false;
      /// \f$\theta\f$ [rad], \f$\dot\theta\f$ [rad/s], M [N m].
      double rotation = 0.0, spin = 0.0, moment = 0.0;
    };

    /**
     * The tilting platens of a lattice (doc/model.md §2c, Grips/Type =
     * rotating), the hook that time_integration::LatticeDynamics's step
     * calls: the rotation \f$\theta\f$ of each obeys \f$J \ddot\theta = M -
     * c J \dot\theta\f$, stepped with the nodes by the same half kicks
     * (first_half_kick() before the nodes' drift, second_half_kick() after
     * the new forces gave update_moments() the moments), and the DOFs a
     * platen grips are driven to displacement().
     *
     * Plain arrays, no deal.II.
     */
    class TiltingPlatens
    {
    public:
      /**
       * Add a platen gripping @p nodes (their reference coordinates in
       * @p reference_position, 3 per node, and masses in @p mass) on a
       * hinge at (@p hinge_x, @p hinge_y) [m]; see LatticeDynamics::
       * add_tilting_platen(). Its TiltingPlaten::nodes (in y) and
       * TiltingPlaten::x_nodes (in x) are the DOFs it moves. Throws
       * std::invalid_argument if the moment of inertia is not positive
       * (and adds nothing).
       */
      const TiltingPlaten &add(const std::vector<double> &reference_position,
                               const std::vector<double> &mass,
                               const std::vector<std::uint32_t> &nodes,
                               const double                      hinge_x,
                               const double                      hinge_y,
                               const bool                        pulled,
                               const bool                        carries_x);

      /// Number of platens.
      std::size_t
      size() const
      {
        return platens.size();
      }

      /// Whether there are none.
      bool
      empty() const
      {
        return platens.empty();
      }

      /// Platen @p p.
      const TiltingPlaten &
      operator[](const std::size_t p) const
      {
        return platens[p];
      }

      /**
       * The first half kick with explicit damping and the drift of every
       * platen, with the moments of the last force evaluation: adds
       * \f$c J \dot\theta^2\f$ of each (before its kick) to @p damping,
       * then \f$\dot\theta \mathrel{+}= h (M/J - c \dot\theta)\f$,
       * \f$\theta \mathrel{+}= \Delta t\,\dot\theta\f$ (@p h = \f$\Delta
       * t/2\f$, @p dt, @p c the damping coefficient).
       */
      void first_half_kick(const double h,
                           const double dt,
                           const double c,
                           double      &damping);

      /// The displacement [m] of a DOF of platen @p p with factor @p factor
      /// (a) and lever @p lever (r [m]) when the grip is at @p U [m]:
      /// \f$a U + \theta r\f$.
      double
      displacement(const std::size_t p,
                   const double      factor,
                   const double      lever,
                   const double      U) const
      {
        return factor * U + platens[p].rotation * lever;
      }

      /**
       * The moments \f$M = \sum_d r_d f_d\f$ of the present bar forces, with
       * @p bar_force_sum as LatticeDynamics::bar_force_sum(nodes, axis,
       * weights) (collective there).
       */
      template <typename BarForceSum>
      void
      update_moments(const BarForceSum &bar_force_sum)
      {
        for (TiltingPlaten &p : platens)
          p.moment
            = bar_force_sum(p.nodes, 1, p.lever_y)
              + (p.x_nodes.empty() ? 0.0
                                   : bar_force_sum(p.x_nodes, 0, p.lever_x));
      }

      /// The second half kick with implicit damping of every platen,
      /// \f$\dot\theta = (\dot\theta + h M / J) / (1 + h c)\f$; adds
      /// \f$c J \dot\theta^2\f$ of each (after its kick) to @p damping.
      void second_half_kick(const double h, const double c, double &damping);

      /// Add \f$\frac12 J \dot\theta^2\f$ of every platen to @p kinetic [J].
      void add_kinetic_energy(double &kinetic) const;

      /**
       * The largest of @p w2 and every platen's bound of
       * \f$\omega^2\f$: with its rotation scaled by its largest lever R,
       * \f$R \sum_d |r_d|\,\mathrm{row}_d / J\f$ over its DOFs d, @p row
       * the Gershgorin row sums of the DOFs (LatticeDynamics::
       * max_frequency_bound()).
       */
      double frequency_bound(const std::vector<double> &row, double w2) const;

      /// \f$(\theta, \dot\theta, M)\f$ of every platen, for checkpoints.
      std::vector<double> state() const;

      /// Restore state(); throws std::invalid_argument if the size does not
      /// match.
      void set_state(const std::vector<double> &state);

    private:
      std::vector<TiltingPlaten> platens;
    };
  } // namespace loading
} // namespace ldemfem

#endif
