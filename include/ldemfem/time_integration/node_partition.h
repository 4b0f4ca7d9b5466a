#ifndef ldemfem_time_integration_node_partition_h
#define ldemfem_time_integration_node_partition_h

#include <ldemfem/lattice/lattice.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * How LatticeDynamics cuts the nodes for its step: chunks of
     * #chunk_nodes consecutive nodes (the unit of partial sums, fixed by the
     * lattice, not by the number of threads), blocks of consecutive chunks
     * (the unit threads and ranks share), the sorted bars of every chunk
     * (those whose smaller node lies in it, a contiguous range of bar ids)
     * and the index of the bars that break that order (the unsorted bars,
     * e.g. platen links) by the chunks of their end nodes.
     *
     * A sorted bar reaches at most #span nodes ahead and a block has at
     * least #span nodes, so a bar of block B ends in B or in the first
     * #span nodes of B + 1 (its halo). Plain arrays, no deal.II; the
     * members are set by the constructor and cut() and only read by the
     * step.
     */
    class NodePartition
    {
    public:
      /// Nodes per chunk (unless a block is smaller).
      static constexpr std::size_t max_chunk_nodes = 256;
      /// Default number of blocks of a large lattice.
      static constexpr std::size_t default_blocks = 64;
      /// Unsorted bars per chunk of partial sums.
      static constexpr std::size_t unsorted_chunk = 1024;

      /**
       * Sort the bars of @p lattice into the sorted prefix (by smaller
       * node, as lattice::Lattice numbers them) and the unsorted rest, and
       * find the bandwidth of the prefix. cut() must follow before the
       * chunks are used.
       */
      explicit NodePartition(const lattice::Lattice &lattice);

      /**
       * Cut the nodes into blocks of about @p nodes_per_block nodes (0: up
       * to #default_blocks blocks of at least four times the bandwidth;
       * raised to the bandwidth if smaller) and those into chunks. With
       * @p row_nodes > 0 (the structured step) a chunk is a row of that many
       * nodes, whose bars reach the next row only; else chunks have up to
       * #max_chunk_nodes nodes and the bandwidth is the bar list's. Also
       * indexes the sorted bars and the unsorted bars' ends by chunk.
       */
      void cut(const std::size_t nodes_per_block, const std::size_t row_nodes);

      /// Number of chunks.
      std::size_t
      n_chunks() const
      {
        return chunk_bar_start.size() - 1;
      }

      /// Number of blocks.
      std::size_t
      n_blocks() const
      {
        return block_chunk_start.size() - 1;
      }

      /// Number of chunks of partial sums of the unsorted bars.
      std::size_t
      n_unsorted_chunks() const
      {
        return (unsorted_bars.size() + unsorted_chunk - 1) / unsorted_chunk;
      }

      /// The first chunk of block @p B with bars that reach the next block
      /// (the tail whose forces on the next block make its halo).
      std::size_t
      tail_chunk(const std::size_t B) const
      {
        const std::size_t nb0 = block_chunk_start[B] * chunk_nodes;
        const std::size_t ne
          = std::min(lattice.n_nodes(), block_chunk_start[B + 1] * chunk_nodes);
        return std::max(nb0, ne > span ? ne - span : 0) / chunk_nodes;
      }

      /// The blocks of rank @p r of @p n_ranks, [first, second): a share of
      /// consecutive blocks.
      std::pair<std::size_t, std::size_t> rank_blocks(const int r,
                                                      const int n_ranks) const;

      /// The chunks of rank @p r of @p n_ranks, [first, second).
      std::pair<std::size_t, std::size_t> rank_chunks(const int r,
                                                      const int n_ranks) const;

      /// The chunks whose positions rank @p r of @p n_ranks reads but
      /// another rank moves: the tail of the block before its first, the
      /// first #span nodes after its last, and the chunks with ends of
      /// unsorted bars (which every rank computes); in increasing order.
      std::vector<std::size_t> ghost_chunks(const int r,
                                            const int n_ranks) const;

      /// Bars [0, n_sorted) are sorted by their smaller node.
      std::size_t n_sorted = 0;
      /// Largest b - a over the sorted bars.
      std::size_t bar_list_span = 0;
      /// How many nodes past the end of its chunk a bar reaches at most (the
      /// bar list's bandwidth, or one row in the structured step).
      std::size_t span = 0;
      /// The block size cut() chose [nodes].
      std::size_t block_nodes = 0;
      /// Nodes per chunk and chunks per block.
      std::size_t chunk_nodes = 0, chunks_per_block = 0;
      /// First sorted bar of every chunk (size n_chunks() + 1).
      std::vector<std::size_t> chunk_bar_start;
      /// First chunk of every block (size n_blocks() + 1).
      std::vector<std::size_t> block_chunk_start;
      /// The unsorted bars, in bar order.
      std::vector<std::uint32_t> unsorted_bars;
      /// Per chunk of nodes, the first of its entries in #unsorted_entries
      /// (n_chunks() + 1 entries).
      std::vector<std::size_t> unsorted_entry_start;
      /// The entries (2 u + side: the first end of unsorted bar u, or its
      /// second) that act on the nodes of each chunk, in bar order.
      std::vector<std::uint32_t> unsorted_entries;

    private:
      const lattice::Lattice &lattice;
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
