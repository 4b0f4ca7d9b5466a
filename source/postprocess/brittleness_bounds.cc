#include <ldemfem/postprocess/brittleness.h>
#include <ldemfem/postprocess/brittleness_bounds.h>

#include <algorithm>
#include <limits>

namespace ldemfem
{
  namespace postprocess
  {
    double
    s_at_ratio(std::vector<SeriesPoint> series, const double level)
    {
      std::sort(series.begin(),
                series.end(),
                [](const SeriesPoint &a, const SeriesPoint &b)
                { return a.s > b.s; });
      for (std::size_t i = 1; i < series.size(); ++i)
      {
        const SeriesPoint &a = series[i - 1], &b = series[i];
        if (a.ratio > level && b.ratio <= level)
          return a.s + (level - a.ratio) * (b.s - a.s) / (b.ratio - a.ratio);
        if (a.ratio <= level)
          break; // the series starts at or below the level: no crossing
      }
      return std::numeric_limits<double>::quiet_NaN();
    }

    BrittlenessBounds
    brittleness_bounds(const std::vector<SeriesPoint> &series)
    {
      return {s_at_ratio(series, 1.4),
              s_at_ratio(series, 1.0 + curve_ratio_tolerance)};
    }
  } // namespace postprocess
} // namespace ldemfem
