#ifndef ldemfem_time_integration_rank_exchange_h
#define ldemfem_time_integration_rank_exchange_h

#include <ldemfem/time_integration/node_partition.h>

#include <mpi.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * What the ranks of LatticeDynamics's step share (see its class
     * documentation, "MPI"): rank r of R takes the blocks
     * NodePartition::rank_blocks(r, R) of the node partition; each step it
     * sends the positions of its nodes that other ranks read and receives
     * those it reads (exchange_positions()), and sums are reduced per block
     * and then added in block order (sum_over_blocks()), so that they are
     * the same bits for any number of ranks. Without set_communicator() (or
     * on one rank) no MPI function is called.
     */
    class RankExchange
    {
    public:
      /// Share among the ranks of @p comm (its rank and size; no MPI
      /// communicator is kept on one rank). assign_blocks() must follow.
      void set_communicator(const MPI_Comm comm);

      /// One rank again (as before set_communicator()).
      void set_single_rank();

      /// This rank.
      int
      rank() const
      {
        return my_rank;
      }

      /// The number of ranks.
      int
      n_ranks() const
      {
        return n_procs;
      }

      /// The communicator (MPI_COMM_NULL on one rank).
      MPI_Comm
      communicator() const
      {
        return comm;
      }

      /// Take this rank's blocks of @p partition and plan which positions
      /// go to and come from each other rank.
      void assign_blocks(const NodePartition &partition);

      /// The first block of this rank.
      std::size_t
      first_block() const
      {
        return my_first_block;
      }

      /// The block after this rank's last.
      std::size_t
      end_block() const
      {
        return my_end_block;
      }

      /// Send the positions (3 per node of @p n_nodes) other ranks read,
      /// receive those this rank reads into @p position.
      void exchange_positions(const NodePartition &partition,
                              const std::size_t    n_nodes,
                              std::vector<double> &position);

      /**
       * Sum @p partial, @p width numbers per block of @p n_blocks (zero in
       * the blocks of other ranks), over the ranks and then over the blocks
       * in block order into @p total (@p width numbers): the same bits for
       * any number of ranks and threads.
       */
      void sum_over_blocks(std::vector<double> &partial,
                           const unsigned int   width,
                           const std::size_t    n_blocks,
                           double              *total) const;

      /**
       * sum_over_blocks() of the @p width numbers per block that
       * @p add_chunk adds, called as `add_chunk(c, p)` for every chunk c of
       * this rank's blocks of @p partition in order, p the @p width sums of
       * c's block; @p partial holds them (its contents are replaced).
       */
      template <typename AddChunk>
      void
      sum_chunks_over_blocks(const NodePartition &partition,
                             std::vector<double> &partial,
                             const unsigned int   width,
                             AddChunk           &&add_chunk,
                             double              *total) const
      {
        const std::size_t nb = partition.n_blocks();
        partial.assign(width * nb, 0.0);
        for (std::size_t B = my_first_block; B < my_end_block; ++B)
          for (std::size_t c = partition.block_chunk_start[B];
               c < partition.block_chunk_start[B + 1];
               ++c)
            add_chunk(c, partial.data() + width * B);
        sum_over_blocks(partial, width, nb, total);
      }

      /// Add @p terms over the ranks, in place (an exact sum if only one
      /// rank has a non-zero entry in each place).
      void add_over_ranks(std::vector<double> &terms) const;

      /**
       * Make @p node_arrays (3 per node of @p n_nodes) and @p bar_array (one
       * per sorted bar, the unsorted ones being computed everywhere) those
       * of the ranks that move them, on every rank.
       */
      void gather(const NodePartition                      &partition,
                  const std::size_t                         n_nodes,
                  const std::vector<std::vector<double> *> &node_arrays,
                  std::vector<double>                      &bar_array) const;

      /// Wall time [s] this rank has spent in exchange_positions() and
      /// sum_over_blocks().
      double
      seconds() const
      {
        return mpi_seconds;
      }

    private:
      MPI_Comm    comm    = MPI_COMM_NULL;
      int         my_rank = 0, n_procs = 1;
      std::size_t my_first_block = 0, my_end_block = 0;
      /// The positions exchanged with one other rank each step: the chunks
      /// sent and received (in chunk order) and their buffers.
      struct Exchange
      {
        int                      peer;
        std::vector<std::size_t> send_chunks, receive_chunks;
        std::vector<double>      send_buffer, receive_buffer;
      };
      std::vector<Exchange> exchanges;
      /// See seconds() (mutable: the sums are const).
      mutable double mpi_seconds = 0.0;
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
