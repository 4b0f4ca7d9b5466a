#ifndef ldemfem_fe_cell_damage_h
#define ldemfem_fe_cell_damage_h

#include <ldemfem/constitutive/damage_curve.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace ldemfem
{
  namespace fe
  {
    /**
     * The isotropic damage of a far field (doc/hybrid.md §10), one damage
     * variable per cell: \f$\sigma = (1 - d_c) C \varepsilon\f$ over cell c,
     * with \f$d_c = d(\kappa_c)\f$ (constitutive::DamageCurve) and
     * \f$\kappa_c\f$ the largest equivalent strain the cell has reached,
     * \f$\varepsilon_{eq} = \max(0, \lambda_{max}(\varepsilon))\f$ (the
     * largest principal strain, tension only) of the strain at the cell's
     * centre, which for a Q1 parallelogram is its mean strain. The cell
     * unloads along its secant (d stays when the strain falls) and never
     * softens (the curve stops at the calibration's peak).
     *
     * The damage of the stiffness follows the law in steps: update()
     * evaluates \f$d(\kappa_c)\f$, apply() hands it to the stiffness (the
     * far field does so once some cell's damage has grown by
     * FarFieldSettings::damage_tolerance). The damaged stiffness is
     * \f$K = K_0 - \sum_c d_c C^T K_c C\f$ with the applied \f$d_c\f$, the
     * elastic matrix minus each damaged cell's share of it, condensed with
     * the far field's constraints; it is a function of the \f$d_c\f$ alone,
     * so the same damage gives the same matrix (after a restart too). An
     * update of the damage at fixed displacement u lowers the elastic
     * energy by \f$\frac12 \sum_c (d_c' - d_c)\, u_c^T K_c u_c\f$: the
     * energy the damage dissipates (update() books it as the step's
     * trapezoidal work does, see there). K stays
     * below \f$K_0\f$ in the order of quadratic forms, so the stable step
     * of the elastic far field stays stable.
     *
     * Cells are kept in the order they are added (the locally owned ones of
     * this rank); state() and set_state() put them in the order of their
     * centres (y, then x, then z), the same on any number of ranks.
     */
    template <int dim>
    class CellDamage
    {
    public:
      /// Damage after @p law, on the ranks of @p communicator.
      CellDamage(const constitutive::DamageCurve &law,
                 const MPI_Comm                   communicator);

      /**
       * Add a locally owned cell: its DOFs @p dofs (global indices), its
       * elastic (weighted) cell matrix @p matrix [N/m], the strain at its
       * centre of each of its shape functions @p centre_strain [1/m], its
       * centre @p centre [m] and its active cell index @p active_index.
       */
      void add_cell(
        const std::vector<dealii::types::global_dof_index> &dofs,
        const dealii::FullMatrix<double>                   &matrix,
        const std::vector<dealii::SymmetricTensor<2, dim>> &centre_strain,
        const dealii::Point<dim>                           &centre,
        const unsigned int                                  active_index);

      /// After the last add_cell(): the cells' order by centre over all
      /// ranks. Collective.
      void finish_setup();

      /**
       * Raise each cell's \f$\kappa_c\f$ to the equivalent strain of @p u
       * (ghosted: every DOF of the locally owned cells readable, the
       * constrained ones filled in) and its damage to \f$d(\kappa_c)\f$.
       * The stiffness keeps the damage last applied (apply()); returns the
       * largest increase pending over it on this rank's cells.
       */
      double update(const dealii::TrilinosWrappers::MPI::Vector &u);

      /**
       * Apply every cell's damage: the one of the stiffness (assemble()) and
       * of cell_damage() becomes the one update() reached. Returns the
       * energy [J] this dissipates on this rank's cells in the step from
       * @p u_before (\f$u^n\f$) to @p u (\f$u^{n+1}\f$, both as for
       * update()), as the explicit step books it: the trapezoidal work of the
       * element forces, \f$-\frac12 (K^n u^n + K^{n+1} u^{n+1}) \cdot
       * (u^{n+1} - u^n)\f$, is the drop of \f$\frac12 u^T K u\f$ plus
       * \f$\frac12 \sum_c (d_c' - d_c)\, (u^n_c)^T K_c u^{n+1}_c\f$, so
       * with this dissipation the energy balance holds as it does for the
       * elastic far field.
       */
      double apply(const dealii::TrilinosWrappers::MPI::Vector &u,
                   const dealii::TrilinosWrappers::MPI::Vector &u_before);

      /**
       * \f$K = K_0 - \sum_c d_c C^T K_c C\f$ into @p stiffness, which has
       * the sparsity of @p elastic (\f$K_0\f$), condensed by
       * @p constraints (a constrained DOF's row keeps a diagonal entry
       * only). Collective.
       */
      void assemble(const dealii::TrilinosWrappers::SparseMatrix &elastic,
                    dealii::TrilinosWrappers::SparseMatrix       &stiffness,
                    const dealii::AffineConstraints<double> &constraints) const;

      /// Number of cells over all ranks.
      std::size_t
      n_cells() const
      {
        return n_global;
      }

      /// \f$\kappa_c\f$ of every cell in the order of the centres, then the
      /// damage applied to each (2 n_cells() values), on the first rank;
      /// empty on the others. Collective.
      std::vector<double> state() const;

      /// Set \f$\kappa_c\f$ (and \f$d(\kappa_c)\f$) and the applied
      /// damage from the 2 n_cells() values at @p values, in the order of
      /// state(), on every rank.
      void set_state(const double *values);

      /// The applied damage of every active cell of the mesh by active cell
      /// index (0 for cells not owned here), for output; @p n_active cells.
      dealii::Vector<float> cell_damage(const unsigned int n_active) const;

    private:
      constitutive::DamageCurve law;
      MPI_Comm                  comm;
      /// Per cell: n DOFs, their n x n matrix (row major) and n strains.
      unsigned int                                 n_cell_dofs = 0;
      std::vector<dealii::types::global_dof_index> dofs;
      std::vector<double>                          matrices;
      std::vector<dealii::SymmetricTensor<2, dim>> strains;
      std::vector<dealii::Point<dim>>              centres;
      std::vector<unsigned int>                    active;
      /// Per cell: \f$\kappa_c\f$, \f$d(\kappa_c)\f$, and the damage of
      /// the stiffness.
      std::vector<double> kappa, damage, applied;
      /// Place of each local cell in the order of the centres.
      std::vector<std::size_t> place;
      std::size_t              n_global = 0;
    };
  } // namespace fe
} // namespace ldemfem

#endif
