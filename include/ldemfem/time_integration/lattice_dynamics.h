#ifndef ldemfem_time_integration_lattice_dynamics_h
#define ldemfem_time_integration_lattice_dynamics_h

#include <ldemfem/lattice/lattice.h>

#include <cstdint>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    /// How a degree of freedom moves.
    enum class DofKind : std::uint8_t
    {
      /// Governed by the equation of motion.
      free = 0,
      /// Held at its reference position.
      fixed = 1,
      /// Moved to its reference position plus the prescribed displacement
      /// u(t) of the grip.
      driven = 2
    };

    /// Energy bookkeeping of a run [J] (MODEL.md §4).
    struct Energies
    {
      /// Work done on the lattice by the driven degrees of freedom,
      /// \f$W = -\sum_n \sum_{i\ \mathrm{driven}} \frac12(f_i^n + f_i^{n+1})
      /// (x_i^{n+1} - x_i^n)\f$, f the bar forces on the node.
      double external_work = 0.0;
      /// Recoverable energy in the bars,
      /// \f$\sum_b \frac12 k_b s_b (l_b - l_{0,b})^2\f$ with s the secant
      /// factor.
      double elastic = 0.0;
      /// \f$\sum \frac12 m v^2\f$ over the free degrees of freedom.
      double kinetic = 0.0;
      /// Work of the damping forces, \f$\int \sum c\, m v^2 \,dt\f$
      /// (trapezoidal over the two half kicks).
      double damping = 0.0;
      /// Energy dissipated by bar damage,
      /// constitutive::dissipated_energy() summed over bars.
      double fracture = 0.0;

      /// \f$W - (U + K + D + W_f)\f$.
      double
      balance_error() const
      {
        return external_work - (elastic + kinetic + damping + fracture);
      }
    };

    /// Numbers of bars by state, counted in the last force evaluation.
    struct BarCounts
    {
      std::size_t undamaged = 0, damaged = 0, broken = 0;
    };

    /**
     * The explicit dynamics of a lattice (MODEL.md §4):
     * \f$M a + c M v + F_{int}(x) = F_{ext}\f$ with lumped M and
     * mass-proportional damping, stepped by central differences in velocity
     * Verlet form. Bar strains come from the current coordinates every step
     * (\f$\varepsilon = (l - l_0)/l_0\f$), so large displacements need
     * nothing more. Each bar follows the bilinear law of
     * constitutive::secant_factor().
     *
     * Plain arrays, no deal.II.
     */
    class LatticeDynamics
    {
    public:
      /**
       * Set up the dynamics of @p lattice whose bars have Young's modulus
       * @p youngs_modulus [Pa], critical strains @p eps_p and limit strains
       * @p eps_r (one per bar). All DOFs are free and at rest at the
       * reference position.
       */
      LatticeDynamics(const lattice::Lattice &lattice,
                      const double            youngs_modulus,
                      std::vector<double>     eps_p,
                      std::vector<double>     eps_r);

      /**
       * Use the nodal masses \f$s_n m_n\f$ instead of the lattice's
       * \f$m_n\f$ (e.g. the bridging-domain weights \f$s = \alpha\f$);
       * @p node_scale has one positive entry per node.
       */
      void
      scale_masses(const std::vector<double> &node_scale);

      /// Set how DOF @p component (0, 1, 2) of @p node moves.
      void
      set_dof_kind(const std::uint32_t node,
                   const unsigned int  component,
                   const DofKind       kind);

      /// The kind of DOF 3 node + component.
      DofKind
      dof_kind(const std::size_t dof) const
      {
        return kinds[dof];
      }

      /**
       * Gershgorin bound of the highest angular frequency [rad/s] over the
       * free DOFs, with the undamaged bar stiffnesses:
       * \f$\omega_{max}^2 \le \max_i \sum_j |K_{ij}| / m_i\f$, where a bar of
       * stiffness k and direction n adds
       * \f$2 k |n_d| (|n_x|+|n_y|+|n_z|)\f$ to the row of each of its end
       * DOFs d.
       */
      double
      max_frequency_bound() const;

      /// Time step \f$\Delta t\f$ [s] and damping coefficient c [1/s].
      void
      set_time_step(const double time_step, const double damping);

      /// Time step [s].
      double
      time_step() const
      {
        return dt;
      }

      /**
       * Advance one step: half kick, drift (driven DOFs go to the reference
       * position plus @p next_displacement [m]), new forces, second half
       * kick, and the energy increments.
       */
      void
      step(const double next_displacement);

      /// Time [s] and number of steps taken.
      double
      time() const
      {
        return current_time;
      }

      /// Sum over @p nodes (in the given order) of component @p axis of the
      /// bar forces on them [N].
      double
      bar_force_sum(const std::vector<std::uint32_t> &nodes,
                    const unsigned int                axis) const;

      /// Energies at the current step (the fracture term is summed here).
      Energies
      energies() const;

      /// Bar counts of the last force evaluation.
      const BarCounts &
      bar_counts() const
      {
        return counts;
      }

      /// Recompute forces, e.g. after positions were set by hand.
      void
      update_forces();

      /// The lattice.
      const lattice::Lattice &lattice;

      /// Current coordinates, 3 per node [m].
      std::vector<double> position;
      /// Velocities at the current step, 3 per node [m/s] (0 on fixed and
      /// driven DOFs).
      std::vector<double> velocity;
      /// Bar forces on the nodes at the current position, 3 per node [N].
      std::vector<double> force;

      /// Nodal masses used in the equations of motion [kg] (the lattice's,
      /// unless scale_masses() changed them).
      std::vector<double> mass;
      /// Axial stiffness \f$E A / l_0\f$ per bar [N/m]; may be scaled
      /// (bridging weights) before the first step.
      std::vector<double> stiffness;
      /// Critical strain per bar.
      std::vector<double> eps_p;
      /// Limit strain per bar.
      std::vector<double> eps_r;
      /// Largest tensile strain seen per bar (the damage history).
      std::vector<double> kappa;

    private:
      /// List the driven DOFs after the kinds changed.
      void
      collect_driven_dofs();

      std::vector<DofKind>      kinds;
      bool                      driven_dofs_valid = false;
      std::vector<double>       inverse_mass; // 0 on fixed and driven DOFs
      std::vector<std::size_t>  driven_dofs;
      std::vector<double>       driven_force_before;
      double                    dt            = 0.0;
      double                    damping_coeff = 0.0;
      double                    current_time  = 0.0;
      double                    displacement  = 0.0;
      double                    elastic_energy = 0.0;
      Energies                  work;
      BarCounts                 counts;

    public:
      /**
       * The scalars of the state that are not in the public arrays, for
       * checkpoints (output/checkpoint.h): with #position, #velocity, #force
       * and #kappa they are the whole state of a run; bar counts and elastic
       * energy follow from update_forces().
       */
      struct ScalarState
      {
        /// Time [s].
        double time = 0.0;
        /// Displacement of the driven DOFs [m].
        double displacement = 0.0;
        /// External work so far [J] (Energies::external_work).
        double external_work = 0.0;
        /// Work of the damping forces so far [J] (Energies::damping).
        double damping = 0.0;
      };

      /// The current ScalarState (lattice_dynamics_checkpoint.cc).
      ScalarState
      scalar_state() const;

      /// Restore @p state, saved by scalar_state(). Restore #position,
      /// #velocity and #kappa too, then call update_forces() (and restore
      /// #force) before the next step().
      void
      set_scalar_state(const ScalarState &state);
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
