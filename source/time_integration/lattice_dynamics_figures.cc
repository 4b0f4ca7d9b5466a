/**
 * @file
 * The figures of LatticeDynamics that the benchmarks and the summary report
 * (its memory, the instruction set of its vector loops, its traffic model),
 * kept apart from the step.
 */

#include <ldemfem/time_integration/lattice_dynamics.h>
#include <ldemfem/time_integration/step_kernels.h>

namespace ldemfem
{
  namespace time_integration
  {
    std::size_t
    LatticeDynamics::memory_consumption() const
    {
      const auto bytes
        = [](const auto &v) { return v.capacity() * sizeof(v[0]); };
      return bytes(position) + bytes(velocity) + bytes(force) + bytes(mass)
             + bars.memory_consumption() + dofs.memory_consumption()
             + bytes(partition.chunk_bar_start)
             + bytes(partition.block_chunk_start) + bytes(halo)
             + bytes(chunk_sums) + bytes(unsorted_sums)
             + bytes(partition.unsorted_bars) + bytes(unsorted_force)
             + bytes(partition.unsorted_entry_start)
             + bytes(partition.unsorted_entries)
             + (rows != nullptr ? rows->memory_consumption() : 0);
    }

    const char *
    LatticeDynamics::vector_instruction_set()
    {
      return step_kernels.name;
    }

    LatticeDynamics::Traffic
    LatticeDynamics::traffic_per_step() const
    {
      Traffic t;
      // Bar loop: two 4-byte node ids, rest length, stiffness, secant factor
      // (8 bytes each) and the float elastic limit; by rows only the last
      // three (the ends and rest lengths follow from the row's pattern).
      t.per_bar = structured() ? 2 * 8 + 4 : 2 * 4 + 3 * 8 + 4;
      // Nodes, once per step (the first half kick runs just ahead of the
      // bar loop and the second half kick right after it, in cache): read
      // x, v, f (3 doubles each) and m, and 1/m per DOF (free_inverse_mass)
      // in the chunks that do not compute it (chunk_free); write x, v and
      // f. Counted as STREAM counts: 8 bytes per double read or written, no
      // write-allocate.
      const double stored
        = dofs.driven_valid()
            ? static_cast<double>(dofs.inverse_mass_start.back() / 3)
            : static_cast<double>(lattice.n_nodes());
      t.per_node = (3 * 24 + 8) + 3 * 24
                   + 24 * stored / static_cast<double>(lattice.n_nodes());
      return t;
    }
  } // namespace time_integration
} // namespace ldemfem
