#include <ldemfem/core/coupling_band.h>
#include <ldemfem/core/parameters.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ldemfem
{
  CouplingBand
  choose_coupling_band(const long   height_modules,
                       const double module_size,
                       const long   band_modules,
                       const long   overlap_modules)
  {
    CouplingBand c;
    c.height_modules    = height_modules;
    c.automatic_band    = band_modules <= 0;
    c.automatic_overlap = overlap_modules <= 0;
    c.overlap_modules
      = c.automatic_overlap ? automatic_overlap_modules : overlap_modules;
    std::ostringstream why;
    if (!c.automatic_band)
    {
      c.band_modules = band_modules;
      why << "band as given";
    }
    else
    {
      const long by_size = static_cast<long>(
        std::ceil(automatic_band_fraction * height_modules - 1e-9));
      const long least = 2 * c.overlap_modules + minimum_breakable_modules;
      c.band_modules   = std::max(by_size, least);
      if ((height_modules - c.band_modules) % 2 != 0)
        ++c.band_modules;
      if (2 * c.band_modules > height_modules)
      {
        c.hybrid = false;
        why << "the automatic band, " << c.band_modules
            << " modules (two overlaps of " << c.overlap_modules
            << " and the least breakable " << minimum_breakable_modules
            << "), would be more than half of the specimen's " << height_modules
            << ": the whole specimen is lattice (no far field)";
      }
      else if (by_size >= least)
        why << "automatic: 0.2 of the height, as in the evidence "
               "(doc/hybrid.md section 11)";
      else
        why << "automatic: the least band, two overlaps of "
            << c.overlap_modules << " and " << minimum_breakable_modules
            << " breakable modules (0.2 of the height would be " << by_size
            << ")";
    }
    if (c.hybrid && c.automatic_overlap)
      why << "; overlap automatic, " << automatic_overlap_modules << " modules";
    c.reason         = why.str();
    c.lattice_height = c.band_modules * module_size;
    c.overlap_width  = c.overlap_modules * module_size;
    return c;
  }

  CouplingBand
  coupling_band(const Parameters &prm)
  {
    const double L = prm.lattice.module_size;
    // A given length is at least one module here (0 means automatic).
    const auto requested = [L](const double length)
    { return length > 0.0 ? std::max(1L, std::lround(length / L)) : 0L; };
    return choose_coupling_band(std::lround(prm.specimen.height / L),
                                L,
                                requested(prm.coupling.lattice_height),
                                requested(prm.coupling.overlap_width));
  }
} // namespace ldemfem
