#ifndef ldemfem_coupling_hybrid_model_h
#define ldemfem_coupling_hybrid_model_h

#include <ldemfem/constitutive/damage_curve.h>
#include <ldemfem/core/parameters.h>
#include <ldemfem/coupling/bridging_domain.h>
#include <ldemfem/coupling/hybrid_geometry.h>
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

/**
 * @file
 * The hybrid model of doc/model.md §8 (issue 4): a central lattice band
 * tied to an elastic finite element far field above and below it by the
 * bridging domain method. See doc/hybrid.md for the equations, the
 * algorithm and the evidence. No deal.II in this header.
 */

namespace ldemfem
{
  namespace fe
  {
    class FarField;
  }

  namespace coupling
  {
    /// Choices of the hybrid model that are not (yet) parameters.
    struct HybridOptions
    {
      /// Degree of the FE_Q elements (1 or 2).
      unsigned int fe_degree = 1;
      /// How the multipliers are solved.
      ConstraintSolver solver = ConstraintSolver::exact;
      /// Floor of the lattice mass weights [-].
      double weight_floor = 1e-3;
      /// 3D far field: growth of the FE cell size in y away from the
      /// overlaps [-] (2D: the quadtree doubles it, see
      /// fe::FarFieldSettings::max_cell_size).
      double fe_growth = 1.25;
      /// Largest FE cell size [m] (3D: in y; 2D: of the square coarse cells,
      /// rounded down to a power of two modules that divides the width); 0:
      /// eight module sizes; one module: uniform cells.
      double fe_max_cell_size = 0.0;
      /// x fixed on the lateral faces x = 0 and x = W of both models
      /// (rollers): the patch and wave tests.
      bool lateral_rollers = false;
      /// The far fields' damage law (fe::CellDamage), updated every
      /// `Coupling/Damage update interval` steps; empty: elastic.
      constitutive::DamageCurve far_field_damage;
    };

    /// The energies of the hybrid model, by part [J].
    struct HybridEnergies
    {
      /// The lattice band (weighted masses and bars).
      time_integration::Energies lattice;
      /// The two far fields together (weighted).
      time_integration::Energies fe;
      /// Energy taken up by the coupling: minus the work of the constraint
      /// forces, \f$-\sum_n \frac12 (g^n + g^{n+1}) \cdot (x^{n+1} -
      /// x^n)\f$ (near 0: the constraint forces do no work on motions that
      /// satisfy the constraint).
      double coupling = 0.0;

      /// External work minus everything stored and dissipated.
      double
      balance_error() const
      {
        return lattice.external_work + fe.external_work
               - (lattice.elastic + fe.elastic + lattice.kinetic + fe.kinetic
                  + lattice.damping + fe.damping + lattice.fracture
                  + fe.fracture + coupling);
      }
    };

    /**
     * The hybrid model: the simulator's lattice band and its dynamics, two
     * elastic far fields (fe::ElasticFarField) and the two bridging domains.
     *
     * Set-up (constructor), in order:
     * - bar stiffnesses \f$k_b \leftarrow \alpha(x_b) k_b\f$ with
     *   \f$x_b\f$ the bar's midpoint;
     * - lattice masses weighted by \f$\alpha\f$: a module gives
     *   \f$\rho L^3 \alpha(x_c)/2\f$ to its centre node and
     *   \f$\rho L^3 \alpha(\frac12(x_n + x_c))/16\f$ to each corner n (alpha
     *   where the corner's share of the module lies), floored at
     *   HybridOptions::weight_floor times the node's own mass; in the bulk
     *   this is \f$\alpha(x_n) m_n\f$, at the lattice's ends it is what keeps
     *   the stable step that of the unweighted lattice;
     * - bars with \f$\alpha < 1\f$ at their midpoint or a bridged end stay
     *   elastic (\f$\varepsilon_p = \varepsilon_r\f$ = DBL_MAX);
     * - lattice z fixed at every node in plane strain (no grips on the
     *   lattice: the supports are FE faces);
     * - far fields with weight \f$1 - \alpha\f$ (fe::ElasticFarField<2> or
     *   <3> after `Coupling/Far field dimension`), the lower face of the
     *   lower one fixed in y, the upper face of the upper one driven in y,
     *   and in x after `Grips/Lateral restraint` as the lattice's grips
     *   (loading::apply_fixed_grips()): true both clamped, false both
     *   sliding with their middle held (fe::FaceSlip::sliding), lower the
     *   lower face clamped and the upper one sliding everywhere
     *   (fe::FaceSlip::sliding_unpinned); with `Grips/Type = rotating` both
     *   faces are rigid platens hinged at their middle
     *   (fe::FarFieldSettings::bottom_hinged, top_hinged; n_platens(),
     *   platen_rotation());
     * - bridged nodes (every lattice node in a closed overlap) located in
     *   the FE mesh, the interpolation matrix N and
     *   \f$A = N M_{fe}^{-1} N^T + M_{lat}^{-1}\f$ factorised.
     *
     * One step (step()): LatticeDynamics::step() and ElasticFarField::step()
     * (half kick with the forces of the previous step, constraint forces
     * included; drift; new forces; second half kick: trial velocities), then
     * the multiplier correction of each bridging domain, whose constraint
     * forces are added to LatticeDynamics::force and ElasticFarField::force
     * for the next first half kick (so after a step those arrays hold bar or
     * element forces plus constraint forces on the bridged DOFs; the support
     * reaction and the energies do not use them).
     *
     * MPI: the far fields are shared among the
     * ranks of the communicator (parallel::distributed::Triangulation); the
     * lattice is shared as LatticeDynamics::set_communicator() shares it
     * (on the same communicator) or, without that call, replicated. The
     * bridging data (the entries of N, the FE values on its columns, the
     * lattice velocities of the bridged nodes) are gathered on every rank;
     * the first rank solves the lower overlap's multipliers, the last rank
     * the upper's, both are gathered, and every rank applies them to the
     * DOFs it owns (doc/hybrid.md section 9, "MPI"). MPI must be
     * initialised (Utilities::MPI::MPI_InitFinalize).
     */
    class HybridModel
    {
    public:
      /**
       * Couple @p dynamics, which must be fresh (stiffness = EA/l0, unscaled
       * masses, all DOFs free, no step taken) and built on a lattice of
       * HybridGeometry::from(prm).lattice_grid(), with its far fields on
       * the ranks of @p communicator; if @p dynamics is shared among ranks
       * (LatticeDynamics::set_communicator()), then among the same ones.
       * @p dynamics must outlive this object. Collective.
       */
      HybridModel(const Parameters                  &prm,
                  time_integration::LatticeDynamics &dynamics,
                  const HybridOptions               &options = HybridOptions(),
                  const MPI_Comm communicator                = MPI_COMM_WORLD);
      ~HybridModel();

      /// The geometry.
      const HybridGeometry &geometry() const;

      /// \f$\max(\omega_{lat}, \omega_{fe,lower}, \omega_{fe,upper})\f$
      /// [rad/s]: the lattice's Gershgorin bound and, per far field, the
      /// smaller of its Gershgorin and element bounds, with the weighted
      /// masses and stiffnesses; the stable step is \f$2/\omega_{max}\f$.
      double max_frequency_bound() const;

      /// Time step [s] and damping coefficient c [1/s] of both models.
      void set_time_step(const double time_step, const double damping);

      /**
       * Advance both models by one step and correct the velocities; the
       * upper FE face goes to @p next_displacement [m] along y.
       */
      void step(const double next_displacement);

      /// The y-force [N] of the lower far field's elements on its fixed
      /// lower face: the support reaction, positive in tension. Stress =
      /// this / (W T).
      double lower_support_force() const;

      /// The same on the driven upper face (negative in tension) [N].
      double upper_grip_force() const;

      /**
       * The totals of both models [J], with the coupling term
       * (HybridEnergies::coupling) counted in `damping`, so that
       * Energies::balance_error() closes.
       */
      time_integration::Energies energies() const;

      /// The energies by part.
      HybridEnergies energy_parts() const;

      /**
       * Write both far fields for ParaView as
       * `directory/fe_lower_NNNN.pvtu` and `directory/fe_upper_NNNN.pvtu`
       * (displacement, velocity, FE weight), NNNN = @p counter; returns the
       * two file names (relative to @p directory) for .pvd records. The
       * lattice band's own output must shift its y by
       * geometry().lattice_bottom.
       */
      std::array<std::string, 2>
      write_fe_fields(const std::string &directory,
                      const unsigned int counter) const;

      /**
       * Wall time [s] this rank has spent in step() so far, by part: the
       * lattice's step, the two far fields' steps, and the coupling (the
       * gathers, the multiplier solves and the corrections).
       */
      std::array<double, 3> step_seconds() const;

      /**
       * Add the state of the far fields and the coupling to the checkpoint
       * entries @p reals, on the first rank of the communicator (nothing on
       * the others): `fe_lower` and `fe_upper`
       * (fe::FarField::checkpoint_state(), in the order of the support
       * points), `hybrid` (the work of the constraint forces, the kinetic
       * energy removed by the corrections and the two damping corrections
       * [J], then for each overlap the number of values of its
       * BridgingDomain::state() and those values). All of it is the same
       * for any number of ranks. The lattice's own arrays are not included.
       * Collective.
       */
      void save_state(std::map<std::string, std::vector<double>> &reals) const;

      /**
       * Restore what save_state() wrote, from @p reals on every rank
       * (written on this or another number of ranks), after the lattice's
       * arrays are restored. Throws std::invalid_argument naming the entry
       * if one is missing or of the wrong size. Collective.
       */
      void
      restore_state(const std::map<std::string, std::vector<double>> &reals);

      /// Active FE cells of both far fields.
      std::size_t n_fe_cells() const;

      /// FE DOFs of both far fields.
      std::size_t n_fe_dofs() const;

      /// Lattice nodes tied to the FE (both overlaps).
      std::size_t n_bridged_nodes() const;

      // --- For tests and diagnostics.

      /// A vector field of specimen coordinates [m] -> [m] or [m/s].
      using VectorField
        = std::function<std::array<double, 3>(const std::array<double, 3> &)>;

      /**
       * Set both models to displacement @p u and velocity @p v (lattice nodes
       * at their specimen positions, FE by nodal interpolation; only free
       * DOFs move), the upper grip to @p grip [m], and recompute the forces.
       * No correction is applied.
       */
      void
      set_state(const VectorField &u, const VectorField &v, const double grip);

      /// Apply the multiplier correction to the current velocities (only
      /// them); returns the kinetic energy removed [J].
      double correct_velocities();

      /// Largest constraint residual \f$|v_{lat} - N v_{fe}|\f$ [m/s].
      double max_constraint_residual() const;

      /// Largest \f$|u_{lat} - N u_{fe}|\f$ [m]: the drift of the bridged
      /// nodes from the FE (the constraint acts on velocities).
      double max_displacement_residual() const;

      /// Largest lattice velocity change of the last correction [m/s].
      double last_lattice_correction() const;

      /// Linear momentum of both models [kg m/s] (collective).
      std::array<double, 3> momentum() const;

      /// Largest |velocity| over the lattice and the far fields [m/s]
      /// (collective).
      double max_speed() const;

      /**
       * The static stiffness [N/m] of the coupled model with its weights,
       * from a direct solve: the bridged lattice DOFs eliminated by
       * \f$u_{lat} = N u_{fe}\f$, the upper face displaced by 1 m, the
       * reaction at the lower support. Independent of the time stepping.
       * With rotating grips the platens' rotations are unknowns too (their
       * moment equilibrium). One rank only (throws std::logic_error
       * otherwise), as linear_force_residual().
       */
      double static_stiffness() const;

      /// The static rotations [rad] of the lower and upper platens
      /// (rotating grips; 0 without) per metre of the upper face's
      /// displacement, from the solve of static_stiffness(). One rank only.
      std::array<double, 2> static_platen_rotations() const;

      /// Number of tilting platens: 2 with `Grips/Type = rotating` (the
      /// lower far field's lower face, hinged at rest, then the upper far
      /// field's upper face, pulled), else 0.
      std::size_t n_platens() const;

      /// The larger of the two far fields'
      /// fe::FarField::largest_principal_strain() [-]: the largest principal
      /// strain outside the overlaps. Collective.
      double far_field_strain() const;

      /// Rotation \f$\theta\f$ [rad] of platen @p p (0: lower, 1: upper)
      /// about z, counter-clockwise positive.
      double platen_rotation(const std::size_t p) const;

      /**
       * The linear patch-test residual of the current state [N]: with the
       * displacements of the free FE DOFs and of the lattice DOFs that are
       * not bridged (the bridged ones taken as \f$N u_{fe}\f$), the largest
       * entry of \f$P^T K P x\f$ over the unknowns (the weighted forces
       * \f$f_{fe} + N^T f_{lat}\f$ on FE DOFs, \f$f_{lat}\f$ on unbridged
       * lattice DOFs, from the linearised lattice). Second entry: the same
       * for the lattice part alone, a force scale.
       */
      std::array<double, 2> linear_force_residual() const;

      /// The lower (0) or upper (1) far field (include
      /// ldemfem/fe/far_field.h to use it).
      const fe::FarField &far_field(const unsigned int which) const;

    private:
      class Impl;
      std::unique_ptr<Impl> impl;
      struct ReducedSystem;
      ReducedSystem reduced_system() const;
      /// The solve of static_stiffness(): the reaction [N/m] and the
      /// platens' rotations [rad/m].
      std::pair<double, std::array<double, 2>> static_solve() const;
    };
  } // namespace coupling
} // namespace ldemfem

#endif
