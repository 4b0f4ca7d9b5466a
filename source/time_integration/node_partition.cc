#include <ldemfem/time_integration/node_partition.h>

#include <algorithm>

namespace ldemfem
{
  namespace time_integration
  {
    NodePartition::NodePartition(const lattice::Lattice &lattice_)
      : lattice(lattice_)
    {
      const std::uint32_t *ends = lattice.bar_nodes.data();
      const std::size_t    n    = lattice.n_bars();
      n_sorted                  = n;
      span                      = 0;
      std::uint32_t last        = 0;
      for (std::size_t b = 0; b < n; ++b)
      {
        const std::uint32_t a = ends[2 * b], c = ends[2 * b + 1];
        if (a < last || c <= a)
        {
          n_sorted = b;
          break;
        }
        last = a;
        span = std::max<std::size_t>(span, c - a);
      }
      bar_list_span = span;
      unsorted_bars.clear();
      for (std::size_t b = n_sorted; b < n; ++b)
        unsorted_bars.push_back(static_cast<std::uint32_t>(b));
    }

    void
    NodePartition::cut(const std::size_t nodes_per_block,
                       const std::size_t row_nodes)
    {
      const std::size_t n_nodes = lattice.n_nodes();
      const bool        by_rows = row_nodes > 0;
      // By rows, a chunk is a row and a row's bars reach the next row only.
      span              = by_rows ? row_nodes : bar_list_span;
      std::size_t block = nodes_per_block;
      if (block == 0)
        block
          = std::max(4 * span, (n_nodes + default_blocks - 1) / default_blocks);
      block            = std::max<std::size_t>({block, span, 1});
      block_nodes      = block;
      chunk_nodes      = by_rows ? row_nodes : std::min(max_chunk_nodes, block);
      chunks_per_block = (block + chunk_nodes - 1) / chunk_nodes;
      const std::size_t n_chunks
        = std::max<std::size_t>(1, (n_nodes + chunk_nodes - 1) / chunk_nodes);

      // First sorted bar of every chunk.
      chunk_bar_start.assign(n_chunks + 1, n_sorted);
      const std::uint32_t *ends = lattice.bar_nodes.data();
      std::size_t          b    = 0;
      for (std::size_t c = 0; c < n_chunks; ++c)
      {
        while (b < n_sorted && ends[2 * b] < c * chunk_nodes)
          ++b;
        chunk_bar_start[c] = b;
      }
      chunk_bar_start[n_chunks] = n_sorted;

      block_chunk_start.clear();
      for (std::size_t c = 0; c < n_chunks; c += chunks_per_block)
        block_chunk_start.push_back(c);
      block_chunk_start.push_back(n_chunks);

      // Unsorted bars: the entries acting on the nodes of each chunk, in bar
      // order (2 u for the first end, 2 u + 1 for the second).
      unsorted_entry_start.assign(n_chunks + 1, 0);
      for (const std::uint32_t bar : unsorted_bars)
        for (unsigned int side = 0; side < 2; ++side)
          ++unsorted_entry_start[lattice.bar_nodes[2 * bar + side] / chunk_nodes
                                 + 1];
      for (std::size_t c = 0; c < n_chunks; ++c)
        unsorted_entry_start[c + 1] += unsorted_entry_start[c];
      unsorted_entries.resize(unsorted_entry_start.back());
      std::vector<std::size_t> fill(unsorted_entry_start.begin(),
                                    unsorted_entry_start.end() - 1);
      for (std::size_t u = 0; u < unsorted_bars.size(); ++u)
        for (unsigned int side = 0; side < 2; ++side)
        {
          const std::size_t c
            = lattice.bar_nodes[2 * unsorted_bars[u] + side] / chunk_nodes;
          unsorted_entries[fill[c]++]
            = static_cast<std::uint32_t>(2 * u + side);
        }
    }

    std::pair<std::size_t, std::size_t>
    NodePartition::rank_blocks(const int r, const int n_ranks) const
    {
      const std::size_t nb = n_blocks(), R = n_ranks;
      return {r * nb / R, (r + 1) * nb / R};
    }

    std::pair<std::size_t, std::size_t>
    NodePartition::rank_chunks(const int r, const int n_ranks) const
    {
      const auto [b0, b1] = rank_blocks(r, n_ranks);
      return {block_chunk_start[b0], block_chunk_start[b1]};
    }

    std::vector<std::size_t>
    NodePartition::ghost_chunks(const int r, const int n_ranks) const
    {
      const auto [first_block, end_block] = rank_blocks(r, n_ranks);
      const auto [c_begin, c_end]         = rank_chunks(r, n_ranks);
      const std::size_t        nb         = n_blocks();
      std::vector<std::size_t> chunks;
      // The tail of the previous block, whose bars reach into this rank's
      // first block (the halo computed in phase 1).
      if (first_block > 0)
        for (std::size_t c = tail_chunk(first_block - 1); c < c_begin; ++c)
          chunks.push_back(c);
      // The first span nodes of the next block, which this rank's last
      // block's bars reach.
      if (end_block < nb)
      {
        const std::size_t s_node = c_end * chunk_nodes;
        for (std::size_t c = c_end; c < block_chunk_start[end_block + 1]
                                    && c * chunk_nodes < s_node + span;
             ++c)
          chunks.push_back(c);
      }
      // The end nodes of the unsorted bars, which every rank computes.
      for (std::size_t c = 0; c + 1 < unsorted_entry_start.size(); ++c)
        if (unsorted_entry_start[c + 1] > unsorted_entry_start[c]
            && (c < c_begin || c >= c_end))
          chunks.push_back(c);
      std::sort(chunks.begin(), chunks.end());
      chunks.erase(std::unique(chunks.begin(), chunks.end()), chunks.end());
      return chunks;
    }
  } // namespace time_integration
} // namespace ldemfem
