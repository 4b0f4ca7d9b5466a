#include <ldemfem/core/memory_estimate.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace ldemfem
{
  namespace
  {
    /// Modules of side @p module_size along @p length (as the models count
    /// them), at least one.
    std::size_t
    modules(const double length, const double module_size)
    {
      const double n = std::round(length / module_size);
      return n < 1 ? 1 : static_cast<std::size_t>(n);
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
    const double L      = prm.lattice.module_size;
    const double height = prm.coupling.enabled ? prm.coupling.lattice_height
                                               : prm.specimen.height;
    // Counted in floating point first: a grid of more than 2^32 modules
    // along an axis cannot be a ModuleGrid, but its estimate can be made.
    const double nx = modules(prm.specimen.width, L), ny = modules(height, L),
                 nz    = modules(prm.specimen.thickness, L);
    const double nodes = (nx + 1) * (ny + 1) * (nz + 1) + nx * ny * nz;
    const double bars  = nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1)
                        + (nx + 1) * (ny + 1) * nz + (nx - 1) * ny * nz
                        + nx * (ny - 1) * nz + nx * ny * (nz - 1)
                        + 8 * nx * ny * nz;
    const double per_node
      = MemoryEstimate::bytes_per_node
        + (prm.material.correlation_length > 0
             ? MemoryEstimate::correlated_field_bytes_per_node
             : 0);
    MemoryEstimate e;
    e.nodes       = static_cast<std::size_t>(nodes);
    e.bars        = static_cast<std::size_t>(bars);
    e.model_bytes = static_cast<std::size_t>(
      MemoryEstimate::bytes_per_bar * bars + per_node * nodes);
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
        << (prm.coupling.enabled ? " in the hybrid's lattice band" : "")
        << "), and " << gib(double(available))
        << " is available to each rank on this machine; a smaller "
           "specimen, a larger Lattice/Module size or a hybrid "
           "(Coupling/Enabled = true) needs less";
    throw InputError(msg.str());
  }
} // namespace ldemfem
