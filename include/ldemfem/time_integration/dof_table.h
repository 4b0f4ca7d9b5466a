#ifndef ldemfem_time_integration_dof_table_h
#define ldemfem_time_integration_dof_table_h

#include <ldemfem/loading/tilting_platens.h>
#include <ldemfem/time_integration/model_state.h>
#include <ldemfem/time_integration/node_partition.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * How the DOFs of LatticeDynamics move, and what its kicks read of
     * that: the DofKind of every DOF, the DOFs that follow another
     * (DofKind::follows), the driven DOFs with their displacement for the
     * present step (the grip's, or that of a tilting platen,
     * loading::TiltingPlatens), and the inverse masses the kicks read.
     *
     * The kinds and followers are edited by LatticeDynamics's calls; the
     * tables of driven DOFs and inverse masses are then stale
     * (driven_valid()) and rebuilt before the next step by
     * list_driven_dofs() and cache_inverse_masses(). The members below the
     * functions are the step's view of the tables (read in its hot loops).
     */
    class DofTable
    {
    public:
      /// @p n_dofs DOFs, all DofKind::free.
      explicit DofTable(const std::size_t n_dofs);

      /// The kind of DOF @p dof.
      DofKind
      kind(const std::size_t dof) const
      {
        return kinds[dof];
      }

      /// The kinds of all DOFs.
      const std::vector<DofKind> &
      all_kinds() const
      {
        return kinds;
      }

      /// Set the kind of DOF @p dof (not DofKind::follows: throws
      /// std::invalid_argument); it follows no other DOF after that.
      void set_kind(const std::size_t dof, const DofKind kind);

      /// Make DOF @p dof follow DOF @p leader (DofKind::follows).
      void add_follower(const std::size_t dof, const std::size_t leader);

      /// The DOF that DOF @p dof follows; @p dof itself if it follows none.
      std::size_t leader_of(const std::size_t dof) const;

      /// Whether any DOF follows another.
      bool
      has_followers() const
      {
        return !followers.empty();
      }

      /// The pairs (follower, leader) of DOF indices, in increasing order.
      const std::vector<std::pair<std::size_t, std::size_t>> &
      follower_pairs() const
      {
        return followers;
      }

      /// Move every DOF that follows another to it in @p position.
      void
      move_followers(std::vector<double> &position) const
      {
        for (const auto &[f, l] : followers)
          position[f] = position[l];
      }

      /// Throw std::logic_error if a free DOF has no positive mass in
      /// @p mass (one per node).
      void check_masses(const std::vector<double> &mass) const;

      /// Whether the tables of driven DOFs and inverse masses are those of
      /// the present kinds, masses and partition.
      bool
      driven_valid() const
      {
        return tables_valid;
      }

      /// Mark the tables stale (after a change of kinds, masses or the
      /// partition).
      void
      invalidate()
      {
        tables_valid = false;
      }

      /**
       * List the driven DOFs in increasing order, each with the
       * displacement @p displacement [m], factor 1 and no platen, but
       * those of @p platens with their levers and factors; index them by
       * the chunks of @p partition.
       */
      void list_driven_dofs(const NodePartition           &partition,
                            const double                   displacement,
                            const loading::TiltingPlatens &platens);

      /**
       * Per chunk of @p partition (@p n_nodes nodes, masses @p mass): whether
       * all its nodes have positive masses and the same free components
       * (#chunk_free; their kicks compute 1/m in cache), and else 1/m per
       * DOF on the free DOFs and 0 on the others in #free_inverse_mass.
       * Marks the tables valid.
       */
      void cache_inverse_masses(const NodePartition       &partition,
                                const std::size_t          n_nodes,
                                const std::vector<double> &mass);

      /// #free_inverse_mass of chunk @p c if its kicks read it, else null.
      const double *
      stored_inverse_mass(const std::size_t c) const
      {
        return chunk_free[c] == general_chunk
                 ? free_inverse_mass.data() + inverse_mass_start[c]
                 : nullptr;
      }

      /// Bytes held by the tables.
      std::size_t memory_consumption() const;

      /// The value of #driven_platen of a DOF no platen moves.
      static constexpr std::size_t no_platen = std::size_t(-1);
      /// The value of #chunk_free for chunks that read #free_inverse_mass.
      static constexpr std::uint8_t general_chunk = 0xff;

      /// The driven DOFs, in increasing order.
      std::vector<std::size_t> driven_dofs;
      /// Per driven DOF: its bar force before the step's drift [N].
      std::vector<double> driven_force_before;
      /// First entry of #driven_dofs in every chunk of nodes.
      std::vector<std::size_t> driven_chunk_start;
      /// Per driven DOF: its displacement for the present step [m] (the
      /// grip's U, or \f$aU + \theta r\f$ on a tilting platen), its lever
      /// r [m] and factor a (1 if the grip's U moves it), its platen (or
      /// #no_platen).
      std::vector<double> driven_target, driven_lever, driven_factor;
      /// See #driven_target.
      std::vector<std::size_t> driven_platen;
      /// Per chunk: the free components (bit d: component d) that all its
      /// nodes share, all of positive mass, so that the kicks compute 1/m
      /// per DOF in cache instead of reading #free_inverse_mass; or
      /// #general_chunk.
      std::vector<std::uint8_t> chunk_free;
      /// 1/m per DOF on the free DOFs (of nodes with mass), 0 on the
      /// others: the kicks' factor, only for the chunks whose kicks read it
      /// (#chunk_free is #general_chunk; in the paper's lattices the grip
      /// rows), one after the other.
      std::vector<double> free_inverse_mass;
      /// Per chunk: the index in #free_inverse_mass of its first DOF (the
      /// next chunk's if it stores none); n_chunks + 1 entries.
      std::vector<std::size_t> inverse_mass_start;

    private:
      std::vector<DofKind> kinds;
      /// The DOFs that follow another: pairs (follower, leader) of DOF
      /// indices.
      std::vector<std::pair<std::size_t, std::size_t>> followers;
      bool                                             tables_valid = false;
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
