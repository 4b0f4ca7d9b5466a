#include <ldemfem/postprocess/curve_characteristics.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace postprocess
  {
    namespace
    {
      /**
       * The displacement where the curve first reaches @p level after index
       * @p peak: the first point i > peak with stress[i] <= level (or
       * < level if @p strict), interpolated linearly between points i - 1
       * and i. NaN if there is none.
       */
      double
      first_crossing(const std::vector<double> &displacement,
                     const std::vector<double> &stress,
                     const std::size_t          peak,
                     const double               level,
                     const bool                 strict)
      {
        for (std::size_t i = peak + 1; i < stress.size(); ++i)
        {
          const bool reached = strict ? stress[i] < level : stress[i] <= level;
          if (!reached)
            continue;
          // stress[i - 1] is above the level (or at it when strict), so
          // the denominator is not zero and the fraction lies in [0, 1].
          const double fraction
            = (level - stress[i - 1]) / (stress[i] - stress[i - 1]);
          return displacement[i - 1]
                 + fraction * (displacement[i] - displacement[i - 1]);
        }
        return std::numeric_limits<double>::quiet_NaN();
      }
    } // namespace

    CurveCharacteristics
    characterize_curve(const std::vector<double> &displacement,
                       const std::vector<double> &stress)
    {
      if (stress.empty() || displacement.size() != stress.size())
        throw std::invalid_argument(
          "characterize_curve: the displacement and stress of a curve must "
          "have the same, non-zero length (got "
          + std::to_string(displacement.size()) + " and "
          + std::to_string(stress.size()) + ")");
      for (std::size_t i = 0; i < stress.size(); ++i)
        if (!(std::isfinite(stress[i]) && std::isfinite(displacement[i])))
          throw std::invalid_argument("characterize_curve: point "
                                      + std::to_string(i)
                                      + " of the curve is not finite");

      CurveCharacteristics c;
      // The first maximum: a later point must be strictly higher.
      for (std::size_t i = 1; i < stress.size(); ++i)
        if (stress[i] > stress[c.peak_index])
          c.peak_index = i;
      c.sigma_p = stress[c.peak_index];
      c.delta_c = displacement[c.peak_index];

      const double nan = std::numeric_limits<double>::quiet_NaN();
      if (c.sigma_p > 0.0)
      {
        // "falls to" 50 %, "falls below" 2 % (as has_failed).
        c.delta_50 = first_crossing(
          displacement, stress, c.peak_index, 0.5 * c.sigma_p, false);
        c.delta_u = first_crossing(
          displacement, stress, c.peak_index, 0.02 * c.sigma_p, true);
      }
      else
      {
        // No tensile peak: the fractions of it mean nothing.
        c.delta_50 = nan;
        c.delta_u  = nan;
      }
      c.delta_50_over_delta_c = c.delta_50 / c.delta_c;
      return c;
    }

    bool
    has_failed(const double peak_stress,
               const double current_stress,
               const double fraction)
    {
      return peak_stress > 0.0 && current_stress < fraction * peak_stress;
    }
  } // namespace postprocess
} // namespace ldemfem
