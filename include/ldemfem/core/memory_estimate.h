#ifndef ldemfem_core_memory_estimate_h
#define ldemfem_core_memory_estimate_h

#include <ldemfem/core/parameters.h>

#include <cstddef>
#include <string>

namespace ldemfem
{
  /**
   * What a model will hold in memory, estimated from its parameters alone
   * (no lattice built), so that a model too large for the machine is
   * refused in one line before anything is allocated (doc/performance.md,
   * "Memory held"). Every MPI rank holds the whole lattice today, so the
   * figures are per rank.
   */
  struct MemoryEstimate
  {
    /// Nodes and bars of the lattice (the prism's grid by
    /// lattice::Lattice::counts(); a dog-bone has fewer; a hybrid's band
    /// only).
    std::size_t nodes = 0, bars = 0;
    /// What the lattice and its dynamics hold [bytes]:
    /// #bytes_per_bar x #bars + #bytes_per_node x #nodes.
    std::size_t model_bytes = 0;

    /**
     * Bytes held per bar [B]: lattice::Lattice 17 (end nodes 8, kind 1,
     * area 8); the bar state of LatticeDynamics 32 (stiffness, eps_p, eps_r,
     * kappa); the structured step 28 (k s 8, elastic limit 4, stiffness in
     * slot order 8, slot of bar and bar of slot 4 + 4).
     */
    static constexpr std::size_t bytes_per_bar = 17 + 32 + 28;
    /**
     * Bytes held per node [B]: lattice::Lattice 33 (reference position 24,
     * mass 8, kind 1); LatticeDynamics 83 (position, velocity, force 3 x 24,
     * mass 8, DOF kinds 3); a correlated fracture-energy field adds its
     * node values, 8 more (#correlated_field_bytes_per_node).
     */
    static constexpr std::size_t bytes_per_node = 33 + 83;
    /// The node values of a correlated field (`Material/Correlation
    /// length` > 0) [B per node].
    static constexpr std::size_t correlated_field_bytes_per_node = 8;
  };

  /// The estimate for the model of @p prm (full lattice or a hybrid's
  /// band, as `Coupling/Enabled` says; the far field is not counted).
  MemoryEstimate estimate_memory(const Parameters &prm);

  /**
   * The memory this process may still take [bytes]: `MemAvailable` of
   * /proc/meminfo, or the cgroup's limit less its usage if that is lower,
   * shared by the @p ranks_here ranks on this machine; 0 if unknown.
   */
  std::size_t available_memory(unsigned int ranks_here);

  /**
   * Throw InputError if the model of @p prm will not fit: if @p resident
   * (what the process holds now [bytes]) plus the estimate exceeds
   * @p available (0: unknown, nothing is checked). The message gives the
   * estimated need, the nodes and bars, and what is available.
   */
  void check_memory(const Parameters &prm,
                    const std::size_t resident,
                    const std::size_t available);
} // namespace ldemfem

#endif
