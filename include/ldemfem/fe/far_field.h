#ifndef ldemfem_fe_far_field_h
#define ldemfem_fe_far_field_h

#include <ldemfem/constitutive/damage_curve.h>
#include <ldemfem/time_integration/model_state.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

/**
 * @file
 * What the far fields of doc/model.md §8 share (FarField): their settings,
 * the DOF kinds, the explicit velocity-Verlet step on the assembled system
 * (the same scheme as the lattice, time_integration::LatticeDynamics), the
 * tilting platens, the face forces, energies and checkpoint state. The
 * meshes and the assembly are ElasticFarField's (fe/elastic_far_field.h).
 *
 *
 * Common choices (FarField):
 * - Linear algebra: an assembled TrilinosWrappers::SparseMatrix and
 *   TrilinosWrappers::MPI::Vector; one matrix-vector product per step, and
 *   the assembled matrix gives the Gershgorin bound of the stable step and
 *   the static solves of the tests.
 * - Lumped mass: row sums of the consistent mass for degree 1 (positive for
 *   Q1); for degree 2 the diagonal scaling of Hinton, Rock and Zienkiewicz
 *   (HRZ: the diagonal of the consistent cell mass scaled to the cell's mass
 *   per component), which is positive for any degree.
 * - MPI: the mesh is a parallel::distributed::Triangulation over the
 *   communicator, each rank assembles and steps its locally owned cells and
 *   DOFs (Trilinos vectors on the locally owned DOFs; the matrix-vector
 *   product imports the ghost values), the hanging-node constraints are
 *   made consistent across the ranks (AffineConstraints::
 *   make_consistent_in_parallel). Sums (energies, momentum) are
 *   Utilities::MPI sums; the face forces are gathered and summed in the
 *   order of the DOFs' positions, the same on any number of ranks.
 */

namespace ldemfem
{
  namespace fe
  {
    using dealii::types::global_dof_index;

    /// What holds a y-face of the far field's box.
    enum class FaceLoad
    {
      /// Traction free (an end of the overlap).
      free,
      /// y and z fixed, x as FarFieldSettings::bottom_slip or top_slip says
      /// (by default fixed too: every component; the lower support).
      fixed,
      /// y moved to the prescribed displacement u(t), z fixed, x as
      /// FarFieldSettings::top_slip or bottom_slip says (by default fixed:
      /// a clamped grip pulled along y).
      driven
    };

    /// The two faces of the box normal to y.
    enum class Face
    {
      bottom,
      top
    };

    /**
     * What a gripped y-face (FaceLoad::fixed or FaceLoad::driven) does along
     * x: the far field's side of `Grips/Lateral restraint` (doc/model.md
     * §2b), mirroring what loading::apply_fixed_grips() does to the
     * lattice's gripped nodes. y is fixed or driven in every case, and in 3D
     * z stays held on the face in every case, as on the lattice's gripped
     * nodes (its frictionless platens slide in x only).
     */
    enum class FaceSlip
    {
      /// x held at every DOF of the face: a clamped grip, no lateral
      /// contraction there (`true`).
      clamped,
      /**
       * A frictionless platen (`false`): x free on the face but at its
       * middle, against a rigid sliding of the far field. The middle is
       * where the lattice holds its face in x, the node(s) nearest
       * \f$x = W/2\f$ among the lattice's: \f$x_m = W/2\f$ if
       * \f$n = W/h\f$ is even, \f$x_m = W/2 \pm h/2\f$ (both) if it is odd
       * (h = FarFieldSettings::cell_size, the module size). A DOF of the
       * face at an \f$x_m\f$ is fixed in x (in 3D every one along z). If
       * \f$x_m\f$ is not a node of the face (2D Q1 with coarse cells of
       * \f$2^k h\f$ at the face and \f$n / 2^k\f$ odd: then \f$x_m = W/2\f$
       * is the midpoint of the face edge of the middle cell, whose end DOFs
       * a < b are at \f$W/2 \mp 2^{k-1} h\f$), the interpolant there is
       * held instead, \f$u_x(x_m) = (u_{x,a} + u_{x,b})/2 = 0\f$: the
       * AffineConstraints line \f$u_{x,b} = -u_{x,a}\f$, condensed like a
       * hanging node (so the face still contracts freely, symmetrically
       * about \f$x_m\f$).
       */
      sliding,
      /// x free at every DOF of the face, the middle too: for a face whose
      /// far field is held against sliding elsewhere (the upper face of
      /// `Grips/Lateral restraint = lower`, the lower face clamped; the
      /// lattice holds no middle node there either).
      sliding_unpinned
    };

    /// Geometry, mesh, material and supports of a far field.
    struct FarFieldSettings
    {
      /// Width along x [m]: the box is \f$[0, W] \times [y_b, y_t] \times
      /// [0, T]\f$.
      double width = 0.05;
      /// Thickness along z [m].
      double thickness = 0.005;
      /// Lower end \f$y_b\f$ of the box [m].
      double y_bottom = 0.0;
      /// Upper end \f$y_t\f$ of the box [m].
      double y_top = 0.05;
      /// Cell size h [m] over the fine band. 3D: also in x and z everywhere;
      /// width and thickness must be whole multiples of it. 2D: the width
      /// must be a whole multiple of it.
      double cell_size = 0.005;
      /// The band \f$[y_{f,0}, y_{f,1}]\f$ [m] meshed with cells of size h in
      /// y (the overlap with the lattice); whole multiples of h from
      /// y_bottom.
      double fine_bottom = 0.0, fine_top = 0.0;
      /// 3D: ratio of the y-sizes of neighbouring cells away from the fine
      /// band (1: uniform). 2D: not used (the quadtree doubles the cell size
      /// at most every two cells, see max_cell_size).
      double growth = 1.25;
      /// Largest cell size [m]; 0: eight times the cell size. 3D: in y. 2D:
      /// the coarse cells are squares of \f$2^k h\f$, the largest power of
      /// two not above it that divides the width (so @p cell_size gives a
      /// uniform mesh); a cell of size s is refined while its distance in y
      /// from the fine band is below 2 s.
      double max_cell_size = 0.0;
      /// Polynomial degree of FE_Q (1 or 2).
      unsigned int degree = 1;
      /// Young's modulus E of the lattice bars [Pa]: the stiffness tensor is
      /// E times lattice::effective_cubic_stiffness(poissons_ratio).
      double youngs_modulus = 75e9;
      /// Poisson's ratio of the lattice [-].
      double poissons_ratio = 0.25;
      /// Density \f$\rho\f$ [kg/m^3].
      double density = 2700.0;
      /// 3D: z fixed at every node. 2D: must be true (the 2D field is plane
      /// strain by construction).
      bool plane_strain = true;
      /// x fixed on the lateral faces x = 0 and x = W (rollers; used by the
      /// patch and wave tests).
      bool lateral_rollers = false;
      /// Supports of the lower and upper y-faces.
      FaceLoad bottom = FaceLoad::free, top = FaceLoad::free;
      /// Along x, what the lower and upper y-faces do where they are gripped
      /// (FaceLoad::fixed or driven; ignored on a free face): clamped (x
      /// held), sliding (frictionless: x free, the middle held) or
      /// sliding_unpinned (x free everywhere). See FaceSlip.
      FaceSlip bottom_slip = FaceSlip::clamped, top_slip = FaceSlip::clamped;
      /**
       * Whether the lower / upper y-face is a rigid platen hinged at the
       * middle of the face, \f$(x_h, y_h) = (W/2, y_b)\f$ / \f$(W/2,
       * y_t)\f$, that tilts freely about z (`Grips/Type = rotating`,
       * doc/model.md §2c; as time_integration::LatticeDynamics::
       * add_tilting_platen() on the lattice). Only on a gripped face: its
       * y-DOFs become DofKind::driven and move as \f$u_y = a U + \theta
       * (x - x_h)\f$, a = 1 on a driven face (U the grip's displacement),
       * a = 0 on a fixed one (hinged at rest); x as the slip says (the
       * platen's x-lever \f$-(y - y_h)\f$ is 0 on the face), z held. The
       * rotation \f$\theta\f$ obeys \f$J \ddot\theta = M - c J
       * \dot\theta\f$ with \f$J = \sum_d m_d r_d^2\f$ over the face's
       * y-DOFs (their lumped masses, levers \f$r_d = x_d - x_h\f$) and the
       * moment \f$M = \sum_d r_d f_d\f$ of the element forces on them,
       * stepped with the field (FarField::step()).
       */
      bool bottom_hinged = false, top_hinged = false;
      /**
       * The far field's damage law (CellDamage, doc/hybrid.md §10); empty:
       * linear elastic.
       */
      constitutive::DamageCurve damage;
      /// Steps between two evaluations of the damage (every step's strain
      /// is seen at the next; 1: every step).
      unsigned int damage_interval = 10;
      /// The stiffness takes the damage evaluated once some cell's has grown
      /// by this much since it was last applied [-] (0: at every
      /// evaluation; CellDamage::apply()).
      double damage_tolerance = 0.002;
      /// The FE weight \f$w(y) = 1 - \alpha(y)\f$ of the bridging domain
      /// [-], multiplying the density and the stiffness in the integrals;
      /// empty: w = 1.
      std::function<double(double)> weight;
    };

    /// One nonzero of the interpolation matrix N: shape function of FE DOF
    /// @p dof (of vector component @p component) at point @p point.
    struct InterpolationEntry
    {
      std::size_t      point;
      unsigned int     component;
      global_dof_index dof;
      double           value;
    };

    /// A vector field of global coordinates, \f$x \mapsto u(x)\f$.
    using VectorField
      = std::function<std::array<double, 3>(const std::array<double, 3> &)>;

    /**
     * What the two discretisations share: the state vectors, the DOF kinds,
     * and the explicit step on the assembled (and, in 2D, condensed) system.
     * Linear elasticity with the lattice's cubic stiffness
     * (\f$C_{11} = \lambda + 2\mu\f$, \f$C_{12} = C_{44} = \lambda\f$,
     * doc/model.md §1 and §8), weighted by w(y):
     * \f$K = \int w\, B^T C B\, dV\f$, lumped
     * \f$M = \mathrm{lump}\int w\, \rho N^T N\, dV\f$ (2D: \f$dV = T\,dA\f$),
     * and the explicit step \f$M a + c M v + K u = 0\f$ in velocity-Verlet
     * form, exactly as time_integration::LatticeDynamics::step() (half kick
     * with explicit damping, drift, forces \f$f = -K u\f$, second half kick
     * with implicit damping). Small strain: the far field stays elastic and
     * its displacements small.
     *
     * DOFs constrained by hanging nodes (2D), and the DOF b of the middle
     * of a sliding face where that middle is not a node (FaceSlip::sliding,
     * \f$u_{x,b} = -u_{x,a}\f$, its mass condensed onto a with the weight
     * 1), have the kind DofKind::fixed, zero mass and zero force: the step
     * never moves them;
     * their values follow from the unconstrained ones where a field is
     * evaluated (write_vtu(); interpolation_at() returns the condensed N).
     */
    class FarField
    {
    public:
      virtual ~FarField() = default;

      /// The settings it was built from.
      const FarFieldSettings &
      settings() const
      {
        return prm;
      }

      /// Space dimension of the mesh (2: plane strain, 3: hexahedra).
      virtual unsigned int dimension() const = 0;

      /// Number of active cells.
      virtual unsigned int n_cells() const = 0;

      /// Number of degrees of freedom (dim per support point, constrained
      /// ones included).
      virtual global_dof_index n_dofs() const = 0;

      /// Number of DOFs constrained: by hanging nodes (2D), and the DOF b
      /// of the middle of a sliding face that is not a node
      /// (FaceSlip::sliding).
      std::size_t
      n_constrained_dofs() const
      {
        return std::count(constrained.begin(), constrained.end(), true);
      }

      /// Whether DOF @p dof (local index) is constrained (by a hanging node
      /// or as the middle of a sliding face, see n_constrained_dofs()).
      bool
      is_constrained(const std::size_t dof) const
      {
        return constrained[dof];
      }

      /**
       * A bound of the highest angular frequency [rad/s] over the free DOFs:
       * the smaller of gershgorin_frequency_bound() and
       * element_frequency_bound() where the latter is proven
       * (element_bound_is_proven()), else the Gershgorin bound; with
       * tilting platens the larger of that and platen_frequency_bound().
       */
      double max_frequency_bound() const;

      /// Gershgorin: \f$\omega_{max}^2 \le \max_i \sum_j |K_{ij}| / m_i\f$
      /// over the free DOFs [rad/s].
      double gershgorin_frequency_bound() const;

      /**
       * The element eigenvalue bound (Irons):
       * \f$\omega_{max}^2 \le \max_e \lambda_{max}(M_e^{-1} K_e)\f$ with
       * the lumped cell masses [rad/s]; much tighter than Gershgorin for Q2.
       * With hanging nodes it is a bound of the condensed system when every
       * constraint weight is non-negative (Q1): then the condensed lumped
       * mass \f$C^T m\f$ only adds mass to the Rayleigh quotient's
       * denominator (\f$(\sum_p C_{cp} u_p)^2 \le \sum_p C_{cp} u_p^2\f$
       * for weights summing to one). Q2 hanging nodes have negative weights
       * (-1/8), for which this does not hold.
       */
      double element_frequency_bound() const;

      /// Whether element_frequency_bound() is proven to bound the condensed
      /// system: no hanging node, or none with a negative weight.
      bool
      element_bound_is_proven() const
      {
        return element_bound_proven;
      }

      /// Time step \f$\Delta t\f$ [s] and damping coefficient c [1/s].
      void set_time_step(const double time_step, const double damping);

      /**
       * Advance one step; the driven DOFs go to @p next_displacement [m].
       * After it, velocity holds the trial velocities at the new time.
       */
      void step(const double next_displacement);

      /// \f$f = -K u\f$ (0 on constrained DOFs), and the elastic energy
      /// \f$\frac12 u^T K u\f$ (so that forces added to `force` afterwards,
      /// e.g. constraint forces, change neither).
      void update_forces();

      /**
       * Set the displacement to the nodal interpolant of @p displacement and
       * the velocity to that of @p velocity (on free DOFs only; 2D takes the
       * x and y components at z = 0); fixed DOFs get 0 and driven DOFs
       * @p driven_displacement [m] (times a on a tilting platen, whose
       * rotation and spin are set to 0), which also becomes the current grip
       * displacement. Then update_forces().
       */
      virtual void set_state(const VectorField &displacement,
                             const VectorField &velocity,
                             const double       driven_displacement)
        = 0;

      /**
       * The largest principal strain [-] now, over the cells wholly outside
       * the overlap (weight 1 at their centre): \f$\max_c \max(0,
       * \lambda_{max}(\varepsilon_c))\f$ with \f$\varepsilon_c\f$ the strain
       * at the centre of cell c, as CellDamage evaluates it. The hybrid's
       * check of its far field against the lattice's first-damage strain
       * (doc/hybrid.md section 11). Collective.
       */
      virtual double largest_principal_strain() const = 0;

      /// Number of tilting platens (FarFieldSettings::bottom_hinged,
      /// top_hinged): 0, 1 or 2, the lower face's first.
      std::size_t
      n_platens() const
      {
        return platens.size();
      }

      /// Rotation \f$\theta\f$ [rad] of platen @p p about z,
      /// counter-clockwise positive.
      double
      platen_rotation(const std::size_t p) const
      {
        return platens[p].rotation;
      }

      /// Moment \f$M = \sum_d r_d f_d\f$ [N m] of the element forces on
      /// platen @p p about its hinge, at the last update_forces().
      double
      platen_moment(const std::size_t p) const
      {
        return platens[p].moment;
      }

      /// How a driven DOF moves: \f$u = a U + r \theta_p\f$ (on platen p;
      /// off a platen a = 1, r = 0, p = no_platen).
      struct DrivenMotion
      {
        /// The DOF (local index).
        std::size_t dof;
        /// a [-]: 1 if the grip's displacement U moves it.
        double factor;
        /// r [m]: its lever about the platen's hinge.
        double lever;
        /// Its platen, or no_platen.
        std::size_t platen;
      };
      /// The platen of a driven DOF that is on none.
      static constexpr std::size_t no_platen = std::size_t(-1);

      /// The motion of every locally owned driven DOF.
      const std::vector<DrivenMotion> &
      driven_motions() const
      {
        return motions;
      }

      /**
       * The platens' row of the Gershgorin bound [rad/s], the rotation
       * scaled by the largest lever R (as the lattice's tilting platens):
       * \f$\omega^2 \le R \sum_d |r_d| \sum_j |K_{dj}| / J\f$ over each
       * platen's DOFs; 0 without platens. (The free DOFs' rows already
       * bound their coupling to the rotation: \f$|K_{i\theta}| / R \le
       * \sum_d |K_{id}|\f$.) Collective.
       */
      double platen_frequency_bound() const;

      /// Sum of component @p component of the element forces \f$f = -Ku\f$
      /// on the DOFs of face @p face [N] (positive along +axis; on the lower
      /// support in tension this is the pull of the body, > 0), added in
      /// the order of the DOFs' positions (x, then z) whichever ranks own
      /// them (collective).
      double face_force(const Face face, const unsigned int component) const;

      /**
       * Energies [J]: external work of the driven DOFs (trapezoidal, as in
       * the lattice; on a tilting platen only the part \f$a\,\Delta U\f$
       * of their motion, the hinge's work), elastic \f$\frac12 u^T K
       * u\f$, kinetic \f$\frac12 \sum m v^2\f$ (plus \f$\frac12 J
       * \dot\theta^2\f$ per platen), damping \f$\int \sum c m v^2 dt\f$
       * (plus \f$c J \dot\theta^2\f$); fracture: the energy dissipated
       * by the far field's damage (0 if elastic, see CellDamage).
       */
      time_integration::Energies energies() const;

      /// Linear momentum \f$\sum_i m_i v_i\f$ per component [kg m/s] (z is 0
      /// in 2D).
      std::array<double, 3> momentum() const;

      /**
       * The state for a checkpoint: displacement [m], velocity [m/s] and
       * force [N] (with whatever was added to it after update_forces(), e.g.
       * constraint forces), n_dofs() values each in the order of the DOFs'
       * support points and components (component, then x, y, z), the same
       * on any number of MPI ranks; then time [s], grip displacement [m],
       * external work and damping work [J]; then, per tilting platen,
       * \f$\theta\f$ [rad], \f$\dot\theta\f$ [rad/s] and M [N m];
       * then, with a damage law, CellDamage::state() (\f$\kappa\f$ and the
       * applied damage of every cell), the dissipated energy [J] and the
       * steps since the last damage evaluation. On the first rank of the
       * communicator; empty on the others.
       * Collective.
       */
      std::vector<double> checkpoint_state() const;

      /**
       * Restore what checkpoint_state() returned, on every rank (written on
       * this or another number of ranks): the elastic energy recomputed from
       * the displacement, the force taken as saved. Throws
       * std::invalid_argument if @p state has another size. Collective.
       */
      void restore_checkpoint_state(const std::vector<double> &state);

      /**
       * The nonzero values of the shape functions at @p points (global
       * coordinates [m]; 2D uses x and y), found with
       * deal.II's point location: each rank searches its locally owned
       * cells (GridTools::Cache::get_locally_owned_cell_bounding_boxes_rtree()
       * and Mapping::transform_real_to_unit_cell()), a point on a cell
       * boundary takes the cell with the lowest centre (y, then x), and the
       * entries found are gathered, so every rank returns all of them, the
       * same for any partition: one entry per (point, DOF), global DOF
       * indices, condensed onto the unconstrained DOFs (a constrained DOF's
       * value is spread over the DOFs it depends on, so the rows still sum
       * to one). Collective. Throws if a point is outside the mesh.
       */
      virtual std::vector<InterpolationEntry> interpolation_at(
        const std::vector<std::array<double, 3>> &points) const = 0;

      /**
       * Write the displacement [m], velocity [m/s] and the weight w as
       * `directory/basename_NNNN.pvtu` (+ .vtu pieces) for ParaView, NNNN =
       * @p counter; returns the .pvtu file name (relative to @p directory)
       * for a .pvd time record.
       */
      virtual std::string write_vtu(const std::string &directory,
                                    const std::string &basename,
                                    const unsigned int counter) const = 0;

      /// How DOF @p dof (locally owned, local index) moves.
      time_integration::DofKind
      dof_kind(const std::size_t dof) const
      {
        return kinds[dof];
      }

      /**
       * Row @p dof (local index) of the stiffness matrix: the local indices
       * of its columns in @p columns and the entries [N/m] in @p values
       * (columns owned by other ranks get numbers::invalid_dof_index: the
       * columns are meaningful on one rank). A constrained DOF's row holds
       * only a diagonal entry, which couples to nothing.
       */
      void stiffness_row(const std::size_t         dof,
                         std::vector<std::size_t> &columns,
                         std::vector<double>      &values) const;

      /// The vector component (0 .. dim - 1) of DOF @p dof (local index).
      unsigned int
      dof_component(const std::size_t dof) const
      {
        return components[dof];
      }

      /// The unconstrained DOFs (local indices) of component @p component
      /// on face @p face.
      const std::vector<std::size_t> &
      face_dof_indices(const Face face, const unsigned int component) const
      {
        return face_dofs[face == Face::bottom ? 0 : 1][component];
      }

      /// The locally owned DOFs; local index i is the i-th of them.
      const dealii::IndexSet &
      locally_owned_dofs() const
      {
        return locally_owned;
      }

      /// Time [s].
      double
      time() const
      {
        return current_time;
      }

      /// The weighted (condensed) stiffness matrix K [N/m].
      dealii::TrilinosWrappers::SparseMatrix stiffness;
      /// Displacement [m], velocity [m/s], force \f$-K u\f$ [N].
      dealii::TrilinosWrappers::MPI::Vector displacement, velocity, force;
      /// Lumped weighted (condensed) mass per DOF [kg].
      dealii::TrilinosWrappers::MPI::Vector mass;
      /// \f$1/m_i\f$ on free DOFs, 0 on fixed, driven and constrained ones
      /// [1/kg], local.
      std::vector<double> inverse_mass;

    protected:
      FarField(const FarFieldSettings &settings, const MPI_Comm communicator);

      /// Count a step of the law's clock; whether this step updates the
      /// law (then step() keeps the displacement before the drift for
      /// update_law()).
      virtual bool
      law_update_due()
      {
        return false;
      }
      /// Update the far field's law before the forces of a step, the
      /// displacement having gone from @p before to #displacement (nothing
      /// for the elastic one). Collective.
      virtual void
      update_law(const dealii::TrilinosWrappers::MPI::Vector &before)
      {
        (void)before;
      }
      /// Number of values of the law's checkpoint state (0: elastic).
      virtual std::size_t
      law_state_size() const
      {
        return 0;
      }
      /// The law's checkpoint state, on the first rank. Collective.
      virtual std::vector<double>
      law_state() const
      {
        return {};
      }
      /// Restore law_state_size() values of the law's state from @p state
      /// (every rank), before the forces are recomputed. Collective.
      virtual void
      set_law_state(const double *state)
      {
        (void)state;
      }
      /// The energy dissipated by the far field's damage [J] (the same on
      /// every rank).
      double damage_work = 0.0;
      /// The displacement before the drift of a step that updates the law.
      dealii::TrilinosWrappers::MPI::Vector displacement_before;

      /// After the DOF kinds, components, face DOFs and constrained flags
      /// are set: inverse masses, driven DOFs and their motions, the
      /// platens, forces.
      void finish_setup();

      /// A rigid platen on a face that tilts about z
      /// (FarFieldSettings::bottom_hinged, top_hinged).
      struct Platen
      {
        /// The face (0: bottom, 1: top) and a (1: pulled by the grip).
        unsigned int face   = 0;
        bool         pulled = false;
        /// Its locally owned y-DOFs (local indices) and their levers r [m].
        std::vector<std::size_t> dofs;
        std::vector<double>      lever;
        /// \f$J\f$ [kg m^2] and the largest lever R [m] (over all ranks).
        double inertia = 0.0, largest_lever = 0.0;
        /// \f$\theta\f$ [rad], \f$\dot\theta\f$ [rad/s], M [N m].
        double rotation = 0.0, spin = 0.0, moment = 0.0;
      };
      std::vector<Platen>       platens;
      std::vector<DrivenMotion> motions;
      /// M of every platen from the present forces (collective).
      void update_platen_moments();
      /// The driven DOFs at a U (+ r theta on a platen) [m].
      void move_driven_dofs(const double grip_displacement);

      FarFieldSettings                                       prm;
      MPI_Comm                                               mpi_communicator;
      dealii::IndexSet                                       locally_owned;
      std::vector<time_integration::DofKind>                 kinds;
      std::vector<unsigned int>                              components;
      std::vector<bool>                                      constrained;
      std::array<std::array<std::vector<std::size_t>, 3>, 2> face_dofs;
      /// The support point (x, z) of each of #face_dofs: the order in which
      /// face_force() adds them.
      std::array<std::array<std::vector<std::array<double, 2>>, 3>, 2>
        face_dof_keys;
      /// face_force() of one face and component: the face DOFs of every
      /// rank (counts and offsets of MPI_Allgatherv), the order of their
      /// keys, and a buffer for the values.
      struct FaceGather
      {
        std::vector<int>         count, first;
        std::vector<std::size_t> order;
        std::vector<double>      values;
      };
      mutable std::array<std::array<FaceGather, 3>, 2> face_gather;
      /// Set up #face_gather from #face_dof_keys (collective).
      void                     order_face_dofs();
      std::vector<std::size_t> driven_dofs;
      std::vector<double>      driven_force_before;
      double                   dt                   = 0.0;
      double                   damping_coeff        = 0.0;
      double                   current_time         = 0.0;
      double                   grip                 = 0.0;
      double                   external_work        = 0.0;
      double                   damping_work         = 0.0;
      double                   element_omega2       = 0.0;
      bool                     element_bound_proven = true;
      /// This rank's part of \f$\frac12 u^T K u\f$ [J].
      double elastic_energy = 0.0;
      /// The support point of each locally owned DOF (local index) [m]; z
      /// is 0 in 2D.
      std::vector<std::array<double, 3>> dof_points;
      /// The place of each locally owned DOF (local index) in the order of
      /// checkpoint_state(), once computed (collective).
      const std::vector<std::size_t>  &checkpoint_order() const;
      mutable std::vector<std::size_t> checkpoint_places;
      mutable bool                     checkpoint_places_ready = false;
    };
  } // namespace fe
} // namespace ldemfem

#endif
