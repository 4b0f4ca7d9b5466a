#include <ldemfem/core/coupling_band.h>
#include <ldemfem/coupling/hybrid_geometry.h>

#include <cmath>
#include <sstream>
#include <string>

namespace ldemfem
{
  namespace coupling
  {
    namespace
    {
      /// n with n L = @p length, or an InputError naming @p name.
      long
      modules_in(const double length, const double L, const char *name)
      {
        const long n = std::lround(length / L);
        if (std::abs(n * L - length) > 1e-9 * L)
        {
          std::ostringstream msg;
          msg << name << " = " << length
              << " m must be a whole multiple of Lattice/Module size = " << L
              << " m";
          throw InputError(msg.str());
        }
        return n;
      }
    } // namespace

    HybridGeometry
    HybridGeometry::from(const Parameters &prm)
    {
      HybridGeometry g;
      g.width                 = prm.specimen.width;
      g.height                = prm.specimen.height;
      g.thickness             = prm.specimen.thickness;
      g.module_size           = prm.lattice.module_size;
      const CouplingBand band = coupling_band(prm);
      g.lattice_height        = band.lattice_height;
      g.overlap_width         = band.overlap_width;
      const double L          = g.module_size;
      if (!band.hybrid)
        throw InputError("Coupling/Lattice height = 0: " + band.reason);
      if (prm.specimen.shape != SpecimenParameters::Shape::prism)
        throw InputError("Coupling/Enabled: the hybrid model needs "
                         "Specimen/Shape = prism");
      const unsigned int dim = prm.coupling.far_field_dimension;
      if (dim != 2 && dim != 3)
        throw InputError("Coupling/Far field dimension = " + std::to_string(dim)
                         + " must be 2 or 3");
      if (dim == 2 && !prm.specimen.plane_strain)
        throw InputError("Coupling/Far field dimension = 2 is a plane-strain "
                         "far field: it needs Specimen/Plane strain = true");
      // A given band or overlap must be whole modules (an automatic one
      // is).
      if (!band.automatic_band)
        modules_in(prm.coupling.lattice_height, L, "Coupling/Lattice height");
      if (!band.automatic_overlap)
        modules_in(prm.coupling.overlap_width, L, "Coupling/Overlap width");
      const long n_h = band.band_modules;
      const long n_w = band.overlap_modules;
      const long n_H = modules_in(g.height, L, "Specimen/Height");
      if (n_w < 1 || 2 * n_w > n_h)
      {
        std::ostringstream msg;
        msg << "Coupling/Overlap width = " << g.overlap_width
            << " m must be at least one module and at most half of "
               "Coupling/Lattice height = "
            << g.lattice_height << " m";
        throw InputError(msg.str());
      }
      if ((n_H - n_h) % 2 != 0 || (n_H - n_h) / 2 < 1)
      {
        std::ostringstream msg;
        msg << "Coupling/Lattice height = " << g.lattice_height
            << " m: Specimen/Height = " << g.height
            << " m minus Lattice height must be a positive even number of "
               "modules (a far field of at least one module above and "
               "below the lattice band)";
        throw InputError(msg.str());
      }
      g.lattice_bottom = 0.5 * (n_H - n_h) * L;
      return g;
    }

    lattice::ModuleGrid
    HybridGeometry::lattice_grid() const
    {
      lattice::ModuleGrid grid;
      grid.n_x         = std::lround(width / module_size);
      grid.n_y         = std::lround(lattice_height / module_size);
      grid.n_z         = std::lround(thickness / module_size);
      grid.module_size = module_size;
      return grid;
    }

    double
    HybridGeometry::alpha(const double y) const
    {
      const double y0 = lattice_bottom, y1 = y0 + lattice_height;
      const double w = overlap_width;
      if (y <= y0 || y >= y1)
        return 0.0;
      if (y < y0 + w)
        return (y - y0) / w;
      if (y > y1 - w)
        return (y1 - y) / w;
      return 1.0;
    }

    bool
    HybridGeometry::in_overlap(const double y) const
    {
      const double tol = 1e-9 * module_size;
      const double y0 = lattice_bottom, y1 = y0 + lattice_height;
      return (y >= y0 - tol && y <= y0 + overlap_width + tol)
             || (y >= y1 - overlap_width - tol && y <= y1 + tol);
    }
  } // namespace coupling
} // namespace ldemfem
