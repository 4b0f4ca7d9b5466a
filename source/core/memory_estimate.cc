#include <ldemfem/core/coupling_band.h>
#include <ldemfem/core/memory_estimate.h>
#include <ldemfem/lattice/lattice.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace ldemfem
{
  namespace
  {
    /// Modules of side @p module_size along @p length (as the models count
    /// them), at least one and at most 2^20.
    unsigned int
    modules(const double length, const double module_size)
    {
      const double n = std::round(length / module_size);
      return n < 1 ? 1u
                   : static_cast<unsigned int>(std::min(n, double(1u << 20)));
    }

    /// The first number in file @p path, or @p otherwise.
    double
    first_number(const std::string &path, const double otherwise)
    {
      std::ifstream in(path);
      double        x = 0;
      return in >> x ? x : otherwise;
    }

    std::string
    gib(const double bytes)
    {
      char text[32];
      std::snprintf(text, sizeof(text), "%.3g GiB", bytes / 1073741824.0);
      return text;
    }
  } // namespace

  MemoryEstimate
  estimate_memory(const Parameters &prm)
  {
    const double       L      = prm.lattice.module_size;
    const CouplingBand band   = coupling_band(prm);
    const double       height = prm.coupling.enabled && band.hybrid
                                  ? band.lattice_height
                                  : prm.specimen.height;
    // The grid the model would build, counted by lattice::Lattice::counts().
    // Each axis is capped at 2^20 modules (5 km of 5 mm modules) so that the
    // counts of a 3D grid cannot overflow, and the bytes at what a size_t
    // holds: such a model is refused either way.
    lattice::ModuleGrid grid;
    grid.n_x                              = modules(prm.specimen.width, L);
    grid.n_y                              = modules(height, L);
    grid.n_z                              = modules(prm.specimen.thickness, L);
    const lattice::Lattice::Counts counts = lattice::Lattice::counts(grid);
    const double                   per_node
      = MemoryEstimate::bytes_per_node
        + (prm.material.correlation_length > 0
             ? MemoryEstimate::correlated_field_bytes_per_node
             : 0);
    MemoryEstimate e;
    e.nodes       = counts.nodes;
    e.bars        = counts.bars;
    e.model_bytes = static_cast<std::size_t>(
      std::min(MemoryEstimate::bytes_per_bar * double(counts.bars)
                 + per_node * double(counts.nodes),
               double(std::numeric_limits<std::size_t>::max() / 2)));
    return e;
  }

  std::size_t
  available_memory(const unsigned int ranks_here)
  {
    double        available = 0;
    std::ifstream meminfo("/proc/meminfo");
    std::string   key;
    double        kib = 0;
    std::string   unit;
    while (meminfo >> key >> kib >> unit)
      if (key == "MemAvailable:")
      {
        available = kib * 1024.0;
        break;
      }
    // A cgroup v2 limit ("max" when there is none: not a number).
    const double limit = first_number("/sys/fs/cgroup/memory.max", -1);
    const double usage = first_number("/sys/fs/cgroup/memory.current", 0);
    if (limit > 0 && (available == 0 || limit - usage < available))
      available = std::max(0.0, limit - usage);
    return static_cast<std::size_t>(available / std::max(1u, ranks_here));
  }

  void
  check_memory(const Parameters &prm,
               const std::size_t resident,
               const std::size_t available)
  {
    if (available == 0)
      return;
    const MemoryEstimate e    = estimate_memory(prm);
    const double         need = double(resident) + double(e.model_bytes);
    if (need <= double(available))
      return;
    std::ostringstream msg;
    msg << "the model will not fit in memory: it needs an estimated "
        << gib(need) << " per rank (" << e.nodes << " nodes, " << e.bars
        << " bars"
        << (prm.coupling.enabled && coupling_band(prm).hybrid
              ? " in the hybrid's lattice band"
              : "")
        << "), and " << gib(double(available))
        << " is available to each rank on this machine; a smaller "
           "specimen, a larger Lattice/Module size or a hybrid "
           "(Coupling/Enabled = true) needs less";
    throw InputError(msg.str());
  }
} // namespace ldemfem
