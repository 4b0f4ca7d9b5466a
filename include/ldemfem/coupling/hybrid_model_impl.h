#ifndef ldemfem_coupling_hybrid_model_impl_h
#define ldemfem_coupling_hybrid_model_impl_h

#include <ldemfem/coupling/bridging_domain.h>
#include <ldemfem/coupling/hybrid_model.h>
#include <ldemfem/fe/far_field.h>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_vector.h>

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

/**
 * @file
 * HybridModel::Impl, the hybrid model's state, for the files that
 * implement HybridModel and only for them: hybrid_model.cc (the step,
 * the corrections, the exchange of the bridged values, energies, state
 * and diagnostics), hybrid_model_setup.cc (the set-up) and
 * hybrid_static_system.cc (the static solves of the tests). With deal.II.
 */

namespace ldemfem
{
  namespace coupling
  {
    class HybridModel::Impl
    {
    public:
      Impl(const Parameters                  &prm,
           time_integration::LatticeDynamics &dynamics,
           const HybridOptions               &options,
           const MPI_Comm                     communicator);

      void weight_lattice();
      void make_far_fields(const Parameters &prm);
      void bridge();

      /// Specimen coordinates of lattice node n.
      std::array<double, 3>
      node_position(const std::size_t n) const
      {
        const std::vector<double> &X = dyn.lattice.reference_position;
        return {{X[3 * n], X[3 * n + 1] + geom.lattice_bottom, X[3 * n + 2]}};
      }

      HybridGeometry                               geom;
      HybridOptions                                options;
      time_integration::LatticeDynamics           &dyn;
      MPI_Comm                                     mpi_communicator;
      std::array<std::unique_ptr<fe::FarField>, 2> far;
      std::array<std::vector<std::uint32_t>, 2>    bridged;
      /// The bridged nodes of both overlaps, ascending.
      std::vector<std::uint32_t>              all_bridged;
      std::array<std::vector<std::size_t>, 2> rows;
      /// N per overlap, its columns numbered 0, 1, ... in the order the
      /// FE DOFs first appear (by point, the same on any partition).
      std::array<std::vector<MatrixEntry>, 2> interpolation;
      /// The global FE DOF of each column of N, and the pairs (column,
      /// local index) of the columns this rank owns.
      std::array<std::vector<fe::global_dof_index>, 2> columns;
      std::array<std::vector<std::pair<std::size_t, std::size_t>>, 2>
                                                     owned_columns;
      std::array<std::unique_ptr<BridgingDomain>, 2> constraint;
      /// FE values on the columns of N, on every rank: velocities and
      /// displacements (gather_state()), and others (gather_columns()).
      std::array<std::vector<double>, 2> column_velocity, column_displacement,
        column_values;
      /// gather_state(): per rank, how many doubles it sends, and the
      /// columns (overlap, column) it owns and the bridged nodes (a range
      /// of all_bridged) it moves, in the order it sends them.
      std::vector<int> gather_count, gather_first;
      std::vector<std::pair<unsigned int, std::size_t>> columns_by_rank;
      std::vector<std::size_t>                          columns_first;
      std::vector<std::array<std::size_t, 2>>           bridged_by_rank;
      std::vector<double> send_buffer, receive_buffer;
      /// Work of the constraint forces [J] and kinetic energy removed by the
      /// velocity corrections [J] (a diagnostic).
      double constraint_work = 0, correction_energy = 0;
      /// Damping coefficient c [1/s].
      double damping = 0;
      /// See HybridModel::step_seconds().
      std::array<double, 3> seconds{{0, 0, 0}};
      /// Damping work of the lattice and the FE not counted by their steps
      /// [J] (see correct_velocities()).
      std::array<double, 2> damping_correction{{0, 0}};

      /// After a correction (or a state set by hand): the work of the
      /// constraint forces over the step, then those forces added to the
      /// force arrays for the next first half kick.
      void constrain_forces();

      /// @p values on the columns of N of overlap @p o, on every rank: each
      /// value from the rank that owns it (a sum over the ranks with one
      /// nonzero term, so exact) [the unit of @p values].
      std::vector<double> &
      gather_columns(const unsigned int                           o,
                     const dealii::TrilinosWrappers::MPI::Vector &values);

      /// Plan gather_state() (after bridge()).
      void plan_gather();

      /**
       * Make the FE velocities and displacements on the columns of N
       * (column_velocity, column_displacement) and the lattice's positions
       * and velocities of the bridged nodes current on every rank, each
       * value from the rank that owns it: one MPI_Allgatherv. Collective.
       */
      void gather_state();

      /// The multipliers of both overlaps [kg m/s], where each starts, and
      /// for MPI_Allgatherv how many each rank sends and from where.
      std::vector<double> multipliers;
      std::array<int, 2>  multipliers_first{{0, 0}};
      std::vector<int>    multipliers_count, multipliers_offset;

      /**
       * #multipliers of the current velocities (after gather_state()): the
       * lower overlap's solved on the first rank, the upper's on the last,
       * then gathered (MPI_Allgatherv), so every rank has both and each
       * solve runs on one rank. Collective.
       */
      void solve_multipliers();

      /// Whether the far fields are shared among several ranks.
      bool
      distributed() const
      {
        return dealii::Utilities::MPI::n_mpi_processes(mpi_communicator) > 1;
      }
    };
  } // namespace coupling
} // namespace ldemfem

#endif
