#include <ldemfem/lattice/specimen_shape.h>

#include <cmath>
#include <stdexcept>

namespace ldemfem
{
  namespace lattice
  {
    std::vector<bool>
    dogbone_modules(const ModuleGrid &g,
                    const double      neck_width,
                    const double      notch_radius)
    {
      const double L = g.module_size;
      const double W = g.n_x * L, H = g.n_y * L;
      const double depth = 0.5 * (W - neck_width);
      if (!(neck_width > 0.0 && neck_width < W))
        throw std::invalid_argument("the neck must be narrower than the "
                                    "width and wider than zero");
      if (!(notch_radius >= depth))
        throw std::invalid_argument("the notch radius must be at least the "
                                    "notch depth (width - neck) / 2");
      const double half_span
        = std::sqrt(notch_radius * notch_radius
                    - (notch_radius - depth) * (notch_radius - depth));
      if (half_span > 0.5 * H)
        throw std::invalid_argument("the notches reach the loaded faces: "
                                    "the specimen is too short for them");
      const double      left_x = depth - notch_radius, right_x = W - left_x;
      const double      centre_y = 0.5 * H;
      const double      r2       = notch_radius * notch_radius;
      std::vector<bool> present(std::size_t(g.n_x) * g.n_y * g.n_z);
      for (unsigned int k = 0; k < g.n_z; ++k)
        for (unsigned int j = 0; j < g.n_y; ++j)
          for (unsigned int i = 0; i < g.n_x; ++i)
          {
            const double x = (i + 0.5) * L, y = (j + 0.5) * L;
            const double dy2 = (y - centre_y) * (y - centre_y);
            const bool   cut = (x - left_x) * (x - left_x) + dy2 < r2
                             || (x - right_x) * (x - right_x) + dy2 < r2;
            present[(std::size_t(k) * g.n_y + j) * g.n_x + i] = !cut;
          }
      return present;
    }
  } // namespace lattice
} // namespace ldemfem
