#ifndef ldemfem_postprocess_brittleness_bounds_h
#define ldemfem_postprocess_brittleness_bounds_h

#include <utility>
#include <vector>

namespace ldemfem
{
  namespace postprocess
  {
    /// One point of a size series: Carpinteri's number s [-] and the
    /// curve's ratio delta_50 / delta_c [-] at one size.
    struct SeriesPoint
    {
      double s, ratio;
    };

    /**
     * The s at which a series' ratio delta_50 / delta_c first falls to
     * @p level, walking from the ductile side (largest s, smallest size)
     * towards the brittle: linear in s between the last point above
     * @p level and the first at or below it,
     * \f$s^* = s_a + (\ell - r_a)(s_b - s_a)/(r_b - r_a)\f$. NaN if the
     * series does not cross it (every point on one side, or fewer than
     * two points). The points may come in any order.
     */
    double s_at_ratio(std::vector<SeriesPoint> series, const double level);

    /// The bounds of s that a size series gives (issue 21, doc/model.md
    /// §6b): where its ratio crosses the two class bounds by curve.
    struct BrittlenessBounds
    {
      /// s where delta_50 / delta_c falls to 1.4 (ductile above) [-].
      double s_ductile;
      /// s where it reaches 1, i.e. falls to 1 + curve_ratio_tolerance
      /// (brittle below) [-].
      double s_brittle;
    };

    /// s_at_ratio() of @p series at 1.4 and at 1 + curve_ratio_tolerance.
    BrittlenessBounds
    brittleness_bounds(const std::vector<SeriesPoint> &series);
  } // namespace postprocess
} // namespace ldemfem

#endif
