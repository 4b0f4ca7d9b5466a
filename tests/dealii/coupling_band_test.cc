/**
 * @file
 * The hybrid's automatic band (core/coupling_band.h, doc/hybrid.md section
 * 11): `Coupling/Lattice height = 0` takes 0.2 of the height, but at least
 * two overlaps and 16 breakable modules, centred on whole modules, and the
 * whole specimen as lattice when that would be more than half of it; an
 * automatic overlap is 2 modules; a given band or overlap is kept. The
 * expected numbers are the formula's by hand, for the series' sizes (modules
 * of 5 mm: b = 0.05 m is 10 modules, 3.5 m is 700) and the evidence's
 * (examples/hybrid-vs-lattice/results-damage.md: 0.2 b and overlaps of 2 at
 * b = 0.5, 1 and 3.5 m).
 */

#include <ldemfem/core/coupling_band.h>
#include <ldemfem/core/parameters.h>

#include <gtest/gtest.h>

#include <string>

namespace
{
  using ldemfem::choose_coupling_band;
  using ldemfem::CouplingBand;

  constexpr double L = 0.005;

  bool
  contains(const std::string &text, const std::string &part)
  {
    return text.find(part) != std::string::npos;
  }
} // namespace

// The evidence's sizes: 0.2 b, overlaps of 2 modules.
TEST(CouplingBand, AutomaticIsAFifthOfTheHeightAtTheEvidencesSizes)
{
  for (const auto &[n_H, n_h] :
       {std::pair<long, long>{100, 20}, {200, 40}, {700, 140}, {150, 30}})
  {
    const CouplingBand c = choose_coupling_band(n_H, L, 0, 0);
    EXPECT_TRUE(c.hybrid) << n_H;
    EXPECT_TRUE(c.automatic_band);
    EXPECT_TRUE(c.automatic_overlap);
    EXPECT_EQ(c.height_modules, n_H);
    EXPECT_EQ(c.band_modules, n_h) << n_H;
    EXPECT_EQ(c.overlap_modules, 2);
    EXPECT_DOUBLE_EQ(c.lattice_height, n_h * L);
    EXPECT_DOUBLE_EQ(c.overlap_width, 2 * L);
    EXPECT_TRUE(contains(c.reason, "0.2 of the height")) << c.reason;
    EXPECT_TRUE(contains(c.reason, "overlap automatic")) << c.reason;
  }
}

// Rounded up to whole modules, then to the height's parity (the band is
// centred: (n_H - n_h) / 2 modules of far field below and above).
TEST(CouplingBand, AutomaticIsCentredOnWholeModules)
{
  // 0.2 x 101 = 20.2 -> 21, and 101 - 21 = 80 is even.
  EXPECT_EQ(choose_coupling_band(101, L, 0, 0).band_modules, 21);
  // 0.2 x 301 = 60.2 -> 61.
  EXPECT_EQ(choose_coupling_band(301, L, 0, 0).band_modules, 61);
  // 0.2 x 299 = 59.8 -> 60, 299 - 60 odd -> 61.
  EXPECT_EQ(choose_coupling_band(299, L, 0, 0).band_modules, 61);
  // The floor (20) on an odd height: 21.
  EXPECT_EQ(choose_coupling_band(99, L, 0, 0).band_modules, 21);
  for (long n_H = 40; n_H <= 800; n_H += (n_H == 40 ? 2 : 1))
  {
    const CouplingBand c = choose_coupling_band(n_H, L, 0, 0);
    ASSERT_TRUE(c.hybrid) << n_H;
    EXPECT_EQ((n_H - c.band_modules) % 2, 0) << n_H;
    EXPECT_GE(c.band_modules - 2 * c.overlap_modules, 16) << n_H;
    EXPECT_GE(10 * c.band_modules, 2 * n_H) << n_H;
    EXPECT_LE(2 * c.band_modules, n_H) << n_H;
  }
}

// Small specimens: the floor of 2 x 2 + 16 = 20 modules (0.1 m), then the
// whole specimen as lattice below 40 modules (b < 0.2 m; 41, odd, would
// need 21 of them).
TEST(CouplingBand, SmallSpecimensTakeTheFloorOrTheWholeSpecimen)
{
  for (const long n_H : {40L, 42L, 50L, 60L, 80L, 90L})
  {
    const CouplingBand c = choose_coupling_band(n_H, L, 0, 0);
    EXPECT_TRUE(c.hybrid) << n_H;
    EXPECT_EQ(c.band_modules, 20) << n_H;
    EXPECT_TRUE(contains(c.reason, "the least band")) << c.reason;
    EXPECT_TRUE(contains(c.reason, "16 breakable modules")) << c.reason;
  }
  for (const long n_H : {10L, 15L, 20L, 30L, 38L, 39L, 41L})
  {
    const CouplingBand c = choose_coupling_band(n_H, L, 0, 0);
    EXPECT_FALSE(c.hybrid) << n_H;
    EXPECT_TRUE(contains(c.reason, "the whole specimen is lattice"))
      << c.reason;
    EXPECT_TRUE(contains(c.reason, "more than half")) << c.reason;
  }
}

// A given overlap widens the floor (2 w + 16); a given band is kept as it
// is (coupling::HybridGeometry::from() checks it), with an automatic
// overlap of 2 modules or the given one.
TEST(CouplingBand, GivenValuesAreKept)
{
  const CouplingBand wide = choose_coupling_band(100, L, 0, 4);
  EXPECT_TRUE(wide.automatic_band);
  EXPECT_FALSE(wide.automatic_overlap);
  EXPECT_EQ(wide.overlap_modules, 4);
  EXPECT_EQ(wide.band_modules, 24);
  EXPECT_FALSE(contains(wide.reason, "overlap automatic")) << wide.reason;

  const CouplingBand given = choose_coupling_band(20, L, 10, 2);
  EXPECT_TRUE(given.hybrid);
  EXPECT_FALSE(given.automatic_band);
  EXPECT_FALSE(given.automatic_overlap);
  EXPECT_EQ(given.band_modules, 10);
  EXPECT_EQ(given.overlap_modules, 2);
  EXPECT_DOUBLE_EQ(given.lattice_height, 0.05);
  EXPECT_TRUE(contains(given.reason, "as given")) << given.reason;

  const CouplingBand band_only = choose_coupling_band(20, L, 10, 0);
  EXPECT_FALSE(band_only.automatic_band);
  EXPECT_TRUE(band_only.automatic_overlap);
  EXPECT_EQ(band_only.overlap_modules, 2);
}

// coupling_band() reads the parameters: 0 is automatic; a given length is
// at least one module here (so a tiny one is not taken for 0).
TEST(CouplingBand, FromParameters)
{
  ldemfem::Parameters prm;
  prm.specimen.width           = 1.0;
  prm.specimen.height          = 1.0;
  prm.coupling.enabled         = true;
  const CouplingBand automatic = ldemfem::coupling_band(prm);
  EXPECT_TRUE(automatic.hybrid);
  EXPECT_EQ(automatic.band_modules, 40);
  EXPECT_DOUBLE_EQ(automatic.lattice_height, 0.2);
  prm.coupling.lattice_height = 0.001;
  const CouplingBand tiny     = ldemfem::coupling_band(prm);
  EXPECT_FALSE(tiny.automatic_band);
  EXPECT_EQ(tiny.band_modules, 1);
  prm.coupling.lattice_height = 0.3;
  prm.coupling.overlap_width  = 0.02;
  const CouplingBand given    = ldemfem::coupling_band(prm);
  EXPECT_EQ(given.band_modules, 60);
  EXPECT_EQ(given.overlap_modules, 4);
}
