/**
 * @file
 * The registry of grips (loading/grip_types.h, issue 18 item 6): each name
 * once, each entry the apply function of its grip and whether it tilts,
 * an unknown name refused naming the known ones; and a grip taken from the
 * registry holds the same nodes as its function called directly.
 */

#include <ldemfem/lattice/lattice.h>
#include <ldemfem/loading/grip_types.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using namespace ldemfem;

TEST(GripTypes, NamesFunctionsAndTilts)
{
  std::set<std::string> names;
  for (const loading::GripType &type : loading::grip_types())
  {
    EXPECT_TRUE(names.insert(type.name).second) << type.name << " twice";
    EXPECT_NE(type.apply, nullptr) << type.name;
    EXPECT_FALSE(type.documentation.empty()) << type.name;
  }
  EXPECT_EQ(loading::grip_type("fixed").apply, &loading::apply_fixed_grips);
  EXPECT_FALSE(loading::grip_type("fixed").tilts);
  EXPECT_EQ(loading::grip_type("rotating").apply,
            &loading::apply_rotating_grips);
  EXPECT_TRUE(loading::grip_type("rotating").tilts);
  try
  {
    loading::grip_type("elastic");
    ADD_FAILURE() << "an unknown grip type was accepted";
  }
  catch (const std::invalid_argument &e)
  {
    EXPECT_EQ(std::string(e.what()),
              "no grip type \"elastic\" (the grip types are fixed, rotating)");
  }
}

TEST(GripTypes, RegistryEntryHoldsTheNodesOfItsFunction)
{
  lattice::ModuleGrid grid;
  grid.n_x = 4;
  grid.n_y = 3;
  for (const std::string name : {"fixed", "rotating"})
  {
    const lattice::Lattice a(grid, 0.25, 2700.0, true),
      b(grid, 0.25, 2700.0, true);
    const std::vector<double> eps_p(a.n_bars(), 1e-4), eps_r(a.n_bars(), 1e-3);
    time_integration::LatticeDynamics da(a, 75e9, eps_p, eps_r),
      db(b, 75e9, eps_p, eps_r);
    const auto direct = (name == "fixed" ? loading::apply_fixed_grips
                                         : loading::apply_rotating_grips)(
      a, 0.0, true, da, loading::LateralRestraint::none);
    const auto registered = loading::grip_type(name).apply(
      b, 0.0, true, db, loading::LateralRestraint::none);
    EXPECT_EQ(direct.lower, registered.lower) << name;
    EXPECT_EQ(direct.upper, registered.upper) << name;
    EXPECT_FALSE(direct.lower.empty()) << name;
  }
}
