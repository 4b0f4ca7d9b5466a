/**
 * @file
 * StructuredRows: the rows of modules of a lattice recognised from its bar
 * list (build()), and the tables of the row kernel (which is in
 * structured_row_kernel.cc).
 */

#include <ldemfem/time_integration/instruction_sets.h>
#include <ldemfem/time_integration/row_families.h>
#include <ldemfem/time_integration/structured_rows.h>

#include <algorithm>
#include <numeric>

namespace ldemfem
{
  namespace time_integration
  {
    namespace
    {
      /// Columns per segment of the row kernel.
      constexpr unsigned int segment = StructuredRows::kernel_segment;

      /// Node of set @p s at column @p i relative to the row's first node,
      /// in a row of R nodes per row of modules.
      std::size_t
      node_in_rows(const unsigned int s,
                   const std::size_t  i,
                   const std::size_t  row,
                   const unsigned int ny,
                   const std::size_t  R)
      {
        const std::size_t r      = s >= c0_up ? row + 1 : row;
        const std::size_t stride = r == ny ? 2 : 3;
        return (r - row) * R + stride * i + s % 3;
      }
    } // namespace

    std::unique_ptr<StructuredRows>
    StructuredRows::build(const lattice::Lattice &lattice)
    {
      const lattice::ModuleGrid &g = lattice.grid();
      if (g.n_z != 1 || g.n_x < 1 || g.n_y < 1)
        return nullptr;
      const std::size_t nx = g.n_x, ny = g.n_y, W = nx + 1;
      const std::size_t R = 3 * nx + 2;
      if (lattice.n_module_nodes() != ny * R + 2 * W)
        return nullptr; // a mask left nodes out
      std::unique_ptr<StructuredRows> rows(new StructuredRows);
      rows->nx = g.n_x;
      rows->ny = g.n_y;

      // Family lengths and offsets, and the bar order, per row type.
      std::array<std::vector<std::pair<std::size_t, std::size_t>>, 3> ends;
      std::array<std::vector<bool>, 3> diagonal_slot;
      for (unsigned int type = 0; type < 3; ++type)
      {
        const std::size_t row = type == 0 ? 0 : type == 1 ? ny - 1 : ny;
        if (type == 0 && ny < 2)
          continue;
        const std::array<std::size_t, n_families> len0
          = {W, nx, nx, W, nx, nx, W, nx, nx, nx - 1, nx, nx, nx, nx, nx};
        for (unsigned int f = 0; f < n_families; ++f)
        {
          std::size_t l = len0[f];
          if (type == 1 && f == 12)
            l = 0;
          if (type == 2 && f != 0 && f != 2 && f != 5)
            l = 0;
          rows->length[type][f] = static_cast<unsigned int>(l);
        }
        // Slots segment by segment, in each the families in turn: the data
        // of a segment's bars is one run of memory.
        std::vector<std::pair<std::size_t, std::size_t>> slot_ends;
        std::vector<unsigned int>                        slot_family;
        rows->offset[type].clear();
        for (std::size_t i0 = 0; i0 < W; i0 += segment)
          for (unsigned int f = 0; f < n_families; ++f)
          {
            rows->offset[type].push_back(
              static_cast<unsigned int>(slot_ends.size()));
            const std::size_t end
              = std::min<std::size_t>(rows->length[type][f], i0 + segment);
            for (std::size_t i = i0; i < end; ++i)
            {
              slot_ends.emplace_back(
                node_in_rows(families[f].a, i, row, g.n_y, R),
                node_in_rows(
                  families[f].b, i + families[f].shift, row, g.n_y, R));
              slot_family.push_back(f);
            }
          }
        diagonal_slot[type].resize(slot_family.size());
        for (std::size_t q = 0; q < slot_family.size(); ++q)
          diagonal_slot[type][q] = families[slot_family[q]].diagonal;
        std::vector<std::uint32_t> order(slot_ends.size());
        std::iota(order.begin(), order.end(), 0u);
        std::sort(order.begin(),
                  order.end(),
                  [&](const std::uint32_t p, const std::uint32_t q)
                  { return slot_ends[p] < slot_ends[q]; });
        rows->slot_of_bar[type] = order;
        rows->bar_of_slot[type].resize(order.size());
        for (std::uint32_t q = 0; q < order.size(); ++q)
          rows->bar_of_slot[type][order[q]] = q;
        ends[type].resize(order.size());
        for (std::size_t q = 0; q < order.size(); ++q)
          ends[type][q] = slot_ends[order[q]];
      }

      // Verify the whole bar list against the pattern.
      const std::uint32_t *bar_nodes = lattice.bar_nodes.data();
      const std::size_t    n_bars    = lattice.n_module_bars();
      if (n_bars < 2)
        return nullptr;
      rows->edge_length     = lattice.rest_length(0); // the first z edge
      rows->diagonal_length = lattice.rest_length(1); // and diagonal
      // Every node of a set at its layer's z (node_in_rows() order: corner
      // at z = 0, at z = L, centre).
      const double *X = lattice.reference_position.data();
      for (unsigned int t = 0; t < 3; ++t)
        rows->layer_zs[t] = X[3 * t + 2];
      for (std::size_t n = 0; n < lattice.n_module_nodes(); ++n)
      {
        const std::size_t  local = n % R, row = n / R;
        const unsigned int t = row == ny ? local % 2 : local % 3;
        if (X[3 * n + 2] != rows->layer_zs[t])
          return nullptr;
      }
      rows->first_bar.assign(ny + 2, 0);
      std::size_t b = 0;
      for (std::size_t row = 0; row <= ny; ++row)
      {
        const unsigned int type = rows->row_type(row);
        const std::size_t  base = row * R;
        rows->first_bar[row]    = b;
        for (std::size_t q = 0; q < ends[type].size(); ++q, ++b)
        {
          if (b >= n_bars || bar_nodes[2 * b] != base + ends[type][q].first
              || bar_nodes[2 * b + 1] != base + ends[type][q].second)
            return nullptr;
          const double l0 = diagonal_slot[type][rows->slot_of_bar[type][q]]
                              ? rows->diagonal_length
                              : rows->edge_length;
          if (lattice.rest_length(b) != l0)
            return nullptr;
        }
      }
      rows->first_bar[ny + 1] = b;
      if (b != n_bars)
        return nullptr;
      rows->law_hints.assign(rows->n_rows() * rows->hints_per_row(), 0);
      return rows;
    }

    std::size_t
    StructuredRows::memory_consumption() const
    {
      std::size_t bytes
        = first_bar.capacity() * sizeof(std::size_t) + law_hints.capacity();
      for (unsigned int t = 0; t < 3; ++t)
        bytes += (slot_of_bar[t].capacity() + bar_of_slot[t].capacity()
                  + offset[t].capacity())
                 * sizeof(std::uint32_t);
      return bytes;
    }

    const char *
    StructuredRows::vector_instruction_set()
    {
      return name(best_instruction_set());
    }
  } // namespace time_integration
} // namespace ldemfem
