#ifndef ldemfem_fe_elastic_far_field_h
#define ldemfem_fe_elastic_far_field_h

#include <ldemfem/fe/cell_damage.h>
#include <ldemfem/fe/far_field.h>

#include <deal.II/base/point.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/affine_constraints.h>

#include <memory>
#include <string>
#include <vector>

/**
 * @file
 * The elastic far field of doc/model.md §8: linear elasticity with deal.II,
 * lumped mass, stepped explicitly by the same velocity-Verlet scheme as the
 * lattice (time_integration::LatticeDynamics). Two discretisations of the
 * same box \f$[0, W] \times [y_b, y_t] \times [0, T]\f$:
 *
 * - ElasticFarField<3>: hexahedra FE_Q(p)^3 on a tensor-product mesh
 *   (GridGenerator::subdivided_hyper_rectangle with step sizes): cells of
 *   the module size in x and z everywhere; in y of the module size over the
 *   fine band [fine_bottom, fine_top] (the overlap) and growing
 *   geometrically away from it. No hanging nodes.
 * - ElasticFarField<2>: plane strain, quadrilaterals FE_Q(p)^2 in the
 *   (x, y) plane, all forces and masses per unit thickness times T. The
 *   mesh is a quadtree (p4est): coarse square cells of \f$2^k h\f$
 *   refined to h over the fine band and graded coarse in x and y away from
 *   it; the hanging nodes are AffineConstraints, the stiffness and the
 *   lumped mass are condensed onto the unconstrained DOFs (\f$C^T K C\f$,
 *   \f$C^T m\f$) and the step works on those only; constrained values are
 *   filled in (AffineConstraints::distribute) where a field is evaluated.
 *   Exactly the 3D field restricted to displacements independent of z with
 *   \f$u_z = 0\f$, at a fraction of its cost.
 *
 * What both share, and the choices of linear algebra, lumped mass and MPI:
 * FarField (fe/far_field.h). The class is implemented in two files:
 * elastic_far_field.cc (assembly, the damage law's hooks, the state, output
 * and point location) and elastic_far_field_mesh.cc (the meshes, the
 * constraints of a sliding face's middle and the DOF kinds).
 */

namespace ldemfem
{
  namespace fe
  {
    /**
     * The far field on a mesh of dimension @p dim (2: plane strain
     * quadrilaterals, graded quadtree with hanging nodes; 3: hexahedra on a
     * graded tensor-product mesh), see the file documentation. Explicitly
     * instantiated for 2 and 3.
     */
    template <int dim>
    class ElasticFarField : public FarField
    {
    public:
      /// Mesh, assemble K and M, and set the DOF kinds of @p settings. At
      /// rest, undeformed. MPI must be initialised.
      explicit ElasticFarField(const FarFieldSettings &settings,
                               const MPI_Comm communicator = MPI_COMM_WORLD);

      unsigned int
      dimension() const override
      {
        return dim;
      }

      unsigned int
      n_cells() const override
      {
        return triangulation.n_global_active_cells();
      }

      global_dof_index
      n_dofs() const override
      {
        return dofs.n_dofs();
      }

      void set_state(const VectorField &displacement,
                     const VectorField &velocity,
                     const double       driven_displacement) override;

      std::vector<InterpolationEntry> interpolation_at(
        const std::vector<std::array<double, 3>> &points) const override;

      std::string write_vtu(const std::string &directory,
                            const std::string &basename,
                            const unsigned int counter) const override;

      double largest_principal_strain() const override;

      /// The DoFHandler.
      const dealii::DoFHandler<dim> &
      dof_handler() const
      {
        return dofs;
      }

      /// The (bi/trilinear) mapping.
      const dealii::Mapping<dim> &
      mapping() const
      {
        return map;
      }

      /// The finite element FE_Q(degree)^dim.
      const dealii::FESystem<dim> &
      finite_element() const
      {
        return fe;
      }

      /// The constraints the system is condensed with: the hanging nodes
      /// (none in 3D) and, for a sliding face whose middle is not a node,
      /// \f$u_{x,b} = -u_{x,a}\f$ (FaceSlip::sliding).
      const dealii::AffineConstraints<double> &
      hanging_node_constraints() const
      {
        return constraints;
      }

    protected:
      /// Every FarFieldSettings::damage_interval steps with a damage law:
      /// the damage from the present displacement, and once some cell's has
      /// grown by FarFieldSettings::damage_tolerance, its dissipation and
      /// the damaged stiffness (CellDamage).
      bool law_update_due() override;
      void
      update_law(const dealii::TrilinosWrappers::MPI::Vector &before) override;
      std::size_t         law_state_size() const override;
      std::vector<double> law_state() const override;
      void                set_law_state(const double *state) override;

    private:
      void make_mesh();
      void assemble();
      /// @p owned (a displacement) with the constrained DOFs filled in and
      /// the ghost entries of the locally owned cells imported. Collective.
      dealii::TrilinosWrappers::MPI::Vector
      distributed(const dealii::TrilinosWrappers::MPI::Vector &owned) const;
      /// Add to #constraints the lines \f$u_{x,b} = -u_{x,a}\f$ of the
      /// sliding faces whose middle is not a node (FaceSlip::sliding), on
      /// every rank that has the middle cell (owned or ghost).
      void constrain_face_middles();
      void set_dof_kinds();

      dealii::parallel::distributed::Triangulation<dim> triangulation;
      dealii::MappingQ1<dim>                            map;
      dealii::FESystem<dim>                             fe;
      dealii::DoFHandler<dim>                           dofs;
      dealii::AffineConstraints<double>                 constraints;
      /// The DOFs b of constrain_face_middles() among the locally relevant
      /// ones (global indices, sorted; the lines of #constraints with the
      /// one entry -1): their lumped mass goes to their a with the weight
      /// \f$|-1| = 1\f$, not -1.
      std::vector<global_dof_index> middle_constrained;
      /// The locally relevant DOFs.
      dealii::IndexSet relevant_dofs;
      /// With a damage law: the cells' damage, the undamaged stiffness
      /// \f$K_0\f$, and the steps since the last update.
      std::unique_ptr<CellDamage<dim>> cell_damage;
      /// The locally owned cells wholly outside the overlap, for
      /// largest_principal_strain(): their DOFs and the strain at their
      /// centre of each of their shape functions, fe.n_dofs_per_cell() per
      /// cell.
      std::vector<global_dof_index>                far_cell_dofs;
      std::vector<dealii::SymmetricTensor<2, dim>> far_cell_strains;
      dealii::TrilinosWrappers::SparseMatrix       elastic_stiffness;
      unsigned int                                 law_clock = 0;
    };

    /**
     * The cell sizes along y of a band [y_b, y_t] that has cells of size h on
     * [y_{f,0}, y_{f,1}] and cells growing by @p growth (up to
     * @p max_size) away from it; each graded part is scaled to fit its
     * length exactly. Sums to y_t - y_b.
     */
    std::vector<double> graded_steps(const double y_bottom,
                                     const double y_top,
                                     const double fine_bottom,
                                     const double fine_top,
                                     const double cell_size,
                                     const double growth,
                                     const double max_size);
    /// The meshes of the two discretisations (elastic_far_field_mesh.cc),
    /// declared here for the translation units that instantiate the class.
    template <>
    void ElasticFarField<2>::make_mesh();
    template <>
    void ElasticFarField<3>::make_mesh();
  } // namespace fe
} // namespace ldemfem

#endif
