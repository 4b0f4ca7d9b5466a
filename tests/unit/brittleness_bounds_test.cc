/**
 * @file
 * The bounds of s read off a size series (postprocess/brittleness_bounds.h):
 * the linear crossing of a level in closed form, any order of the points,
 * NaN where the series does not cross, and the bounds of the paper's own
 * series (Table 7, data/paper/table7_ldem_granite.csv: delta_sol / delta_c
 * against s): 1.4 is crossed between b = 0.15 and 0.2 m, 1.05 between 0.5
 * and 0.75 m.
 */

#include <ldemfem/postprocess/brittleness.h>
#include <ldemfem/postprocess/brittleness_bounds.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using ldemfem::postprocess::SeriesPoint;

TEST(BrittlenessBounds, LinearCrossing)
{
  // ratio = 1 + (s - 0.5): crosses 1.4 at s = 0.9 and 1.05 at s = 0.55.
  std::vector<SeriesPoint> series;
  for (const double s : {2.0, 1.5, 1.0, 0.8, 0.6, 0.5, 0.4})
    series.push_back({s, 1.0 + (s - 0.5)});
  const auto bounds = ldemfem::postprocess::brittleness_bounds(series);
  EXPECT_NEAR(bounds.s_ductile, 0.9, 1e-14);
  EXPECT_NEAR(bounds.s_brittle, 0.55, 1e-14);
  // The order of the points does not matter.
  std::swap(series[0], series[4]);
  std::swap(series[2], series[6]);
  EXPECT_NEAR(ldemfem::postprocess::s_at_ratio(series, 1.4), 0.9, 1e-14);
}

TEST(BrittlenessBounds, InterpolatesBetweenTheBracket)
{
  // (2, 1.6) and (1, 1.2): 1.4 is half-way, s = 1.5.
  EXPECT_DOUBLE_EQ(ldemfem::postprocess::s_at_ratio({{1.0, 1.2}, {2.0, 1.6}},
                                                    1.4),
                   1.5);
  // A point exactly at the level is where it is reached.
  EXPECT_DOUBLE_EQ(ldemfem::postprocess::s_at_ratio({{2.0, 1.6}, {1.0, 1.4}},
                                                    1.4),
                   1.0);
}

TEST(BrittlenessBounds, NaNWhereTheSeriesDoesNotCross)
{
  using ldemfem::postprocess::s_at_ratio;
  EXPECT_TRUE(std::isnan(s_at_ratio({{2.0, 1.6}, {1.0, 1.5}}, 1.4)));
  EXPECT_TRUE(std::isnan(s_at_ratio({{2.0, 1.3}, {1.0, 1.2}}, 1.4)));
  EXPECT_TRUE(std::isnan(s_at_ratio({{2.0, 1.6}}, 1.4)));
  EXPECT_TRUE(std::isnan(s_at_ratio({}, 1.4)));
}

// The paper's own series: the bounds Fig. 10's points give by these rules.
TEST(BrittlenessBounds, PaperSeries)
{
  std::ifstream in(LDEMFEM_SOURCE_DIR "/data/paper/table7_ldem_granite.csv");
  ASSERT_TRUE(in) << "data/paper/table7_ldem_granite.csv";
  std::string                line;
  std::vector<SeriesPoint>   series;
  std::map<int, SeriesPoint> by_size; // b [mm]
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#' || line[0] == 'b')
      continue;
    std::vector<double> v;
    std::stringstream   row(line);
    std::string         cell;
    while (std::getline(row, cell, ','))
      v.push_back(std::stod(cell));
    // delta_sol / delta_c against s: columns 8 / 4 and 9.
    series.push_back({v[9], v[8] / v[4]});
    by_size[static_cast<int>(v[0])] = series.back();
  }
  ASSERT_EQ(series.size(), 13u);
  const auto bounds  = ldemfem::postprocess::brittleness_bounds(series);
  const auto between = [&](const int a, const int b, const double level)
  {
    const SeriesPoint p = by_size.at(a), q = by_size.at(b);
    return p.s + (level - p.ratio) * (q.s - p.s) / (q.ratio - p.ratio);
  };
  // 1.4: between b = 0.15 m (s 1.90, 103/64 = 1.61) and 0.2 m (s 1.64,
  // 110/85 = 1.29).
  EXPECT_NEAR(bounds.s_ductile, between(150, 200, 1.4), 1e-12);
  EXPECT_NEAR(bounds.s_ductile, 1.727, 0.002);
  // 1.05: 0.5 m is still above (216/205 = 1.054), 0.75 m at 1.00: between
  // them, s = 1.03 (Fig. 10's brittle bound is 0.7: the paper's bound is not
  // where its own series reaches 1).
  EXPECT_NEAR(bounds.s_brittle, between(500, 750, 1.05), 1e-12);
  EXPECT_NEAR(bounds.s_brittle, 1.027, 0.002);
}
