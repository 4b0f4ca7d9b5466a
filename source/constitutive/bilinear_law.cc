#include <ldemfem/constitutive/bilinear_law.h>

#include <cmath>

namespace ldemfem
{
  namespace constitutive
  {
    double
    critical_strain(const double fracture_energy,
                    const double d_eq,
                    const double youngs_modulus)
    {
      return std::sqrt(fracture_energy / (d_eq * youngs_modulus));
    }

    double
    limit_strain_ratio(const double d_eq,
                       const double phi,
                       const double bar_length)
    {
      return d_eq * (fracture_area_coefficient / phi) * (2.0 / bar_length);
    }
  } // namespace constitutive
} // namespace ldemfem
