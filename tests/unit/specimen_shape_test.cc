// Dog-bone specimens (van Vliet, paper Fig. 3 and Table 3): neck 0.6 D,
// notch radius r = 0.725 D, height 1.5 D. Expected numbers: circle geometry
// (the notch spans 0.25 D <= y <= 1.25 D; the neck at mid-height is 0.6 D
// wide), and the removed area of the two circular segments, to the
// resolution of the module grid.
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/lattice/specimen_shape.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace ldemfem::lattice;

namespace
{
  ModuleGrid
  van_vliet_grid(unsigned int modules_per_D)
  {
    ModuleGrid g;
    g.n_x         = modules_per_D;
    g.n_y         = modules_per_D * 3 / 2;
    g.n_z         = 1;
    g.module_size = 0.05 / modules_per_D; // D = 50 mm (type A)
    return g;
  }

  bool
  at(const std::vector<bool> &m, const ModuleGrid &g, unsigned i, unsigned j)
  {
    return m[std::size_t(j) * g.n_x + i];
  }
} // namespace

TEST(DogBone, NeckEndsAndArea)
{
  const ModuleGrid g    = van_vliet_grid(40);
  const double     D    = 0.05;
  const auto       mask = dogbone_modules(g, 0.6 * D, 0.725 * D);
  const unsigned   mid  = g.n_y / 2;
  // Width of the neck row and of the end rows, in modules.
  unsigned neck = 0, end = 0;
  for (unsigned i = 0; i < g.n_x; ++i)
  {
    neck += at(mask, g, i, mid);
    end += at(mask, g, i, 0);
  }
  EXPECT_EQ(end, g.n_x);
  EXPECT_NEAR(neck * g.module_size, 0.6 * D, g.module_size);
  // The straight ends: rows below 0.25 D are complete.
  for (unsigned j = 0; (j + 1) * g.module_size < 0.25 * D; ++j)
    for (unsigned i = 0; i < g.n_x; ++i)
      EXPECT_TRUE(at(mask, g, i, j)) << i << "," << j;
  // Removed area = 2 circular segments of radius r and chord 1.0 D.
  const double r = 0.725 * D, depth = 0.2 * D;
  const double theta   = 2 * std::acos((r - depth) / r);
  const double segment = 0.5 * r * r * (theta - std::sin(theta));
  std::size_t  removed = 0;
  for (const bool p : mask)
    removed += !p;
  const double removed_area = removed * g.module_size * g.module_size;
  EXPECT_NEAR(removed_area, 2 * segment, 0.03 * 2 * segment);
  // The lattice of the mask is symmetric: as many nodes left and right.
  const Lattice lat(g, 0.25, 2700, true, mask);
  std::size_t   left = 0, right = 0;
  for (std::size_t n = 0; n < lat.n_nodes(); ++n)
  {
    const double x = lat.reference_position[3 * n];
    left += x < 0.5 * D - 1e-12;
    right += x > 0.5 * D + 1e-12;
  }
  EXPECT_EQ(left, right);
}

TEST(DogBone, ImpossibleGeometriesAreRejected)
{
  const ModuleGrid g = van_vliet_grid(20);
  EXPECT_THROW(dogbone_modules(g, 0.0, 0.03), std::invalid_argument);
  EXPECT_THROW(dogbone_modules(g, 0.06, 0.03), std::invalid_argument);
  EXPECT_THROW(dogbone_modules(g, 0.03, 0.005), std::invalid_argument);
  // A radius so large that the notch reaches the loaded faces.
  EXPECT_THROW(dogbone_modules(g, 0.03, 1.0), std::invalid_argument);
}
