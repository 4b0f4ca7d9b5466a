// The hybrid between frictionless platens (Grips/Lateral restraint = false on
// its FE faces, fe::FaceSlip::sliding) against the full lattice between
// frictionless platens, run by the simulator itself (ldemfem::Simulator, the
// parameters as `--set` gives them) on the default granite at b = 0.2 m,
// seed 1, to just past the peak (Loading/Final displacement = 100 um; the
// full lattice peaks at 85 um). The hybrid has the configuration of
// examples/hybrid-vs-lattice/ (band 0.8 b = 0.16 m, overlaps of 4 modules).
// Expected:
// - sigma_p within 3 % of the full lattice's. Why 3 %: it is issue 4's
//   criterion for the hybrid's peak (doc/hybrid.md section 7), and what
//   separates the two runs is not round-off but two realizations: the band
//   draws other bar strengths than the full lattice (another lattice), the
//   seed-to-seed CV of sigma_p at this size is 0.5-1.5 %, and a band of
//   0.8 b is 0.3-1.2 % stronger on average (doc/hybrid.md section 7: the
//   peak rises as the breakable band thins). Measured (commit of this test,
//   examples/hybrid-vs-lattice/results-frictionless.md): 13.653 against
//   13.489 MPa, +1.2 %.
// - the energy balance of the hybrid run within 1e-6 of the external work
//   (measured -7e-9; a run to failure closes to ~1e-8, README), i.e. the
//   sliding faces add no unaccounted work; the lattice's likewise.
// - the same class by s, and the hybrid's delta_c shorter (the pre-peak
//   damage of the region the far field replaces, doc/hybrid.md section 7:
//   63.6 against 85.0 um here).
// The same between rotating grips (Grips/Type = rotating, frictionless:
// each face a hinged platen, on the lattice as on the FE faces,
// doc/model.md §2c): sigma_p 13.644 against 13.472 MPa (+1.3 %, held to 3
// % for the same reasons), the energy balance (the platens' kinetic energy
// and damping counted) 2e-7 and 1e-7 of W (held to 1e-6), and both
// summaries report the platens' rotations at the peak (1e-5 rad here).
#include <ldemfem/core/parameters.h>
#include <ldemfem/core/simulator.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mpi_environment.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace
{
  namespace fs = std::filesystem;

  /// Run the simulator with the `--set` assignments @p sets (plus the
  /// common ones) into a fresh scratch directory; return its summary.json.
  nlohmann::json
  run(const std::string &name, std::vector<std::string> sets)
  {
    const fs::path out
      = fs::temp_directory_path() / ("ldemfem-hybrid-grips-" + name);
    fs::remove_all(out);
    for (const std::string &s :
         {std::string("Output directory=") + out.string(),
          std::string("Output/Plots=false"),
          std::string("Specimen/Width=0.2"),
          std::string("Specimen/Height=0.2"),
          std::string("Grips/Lateral restraint=false"),
          std::string("Loading/Final displacement=1e-4"),
          std::string("Random seed=1")})
      sets.push_back(s);
    const ldemfem::Parameters prm = ldemfem::read_parameters("", sets);
    ldemfem::RunOptions       options;
    options.quiet = true;
    ldemfem::Simulator(prm, options).run();
    std::ifstream in(out / "summary.json");
    return nlohmann::json::parse(in);
  }
} // namespace

TEST(HybridGrips, FrictionlessHybridPeaksWithTheFrictionlessLattice)
{
  const nlohmann::json lattice = run("lattice", {});
  const nlohmann::json hybrid  = run("hybrid",
                                    {"Coupling/Enabled=true",
                                      "Coupling/Lattice height=0.16",
                                      "Coupling/Overlap width=0.02",
                                      "Coupling/Far field law=elastic"});
  const auto          &l       = lattice["results"];
  const auto          &h       = hybrid["results"];
  const double         sp_l = l["sigma_p"], sp_h = h["sigma_p"];
  const double         dc_l = l["delta_c"], dc_h = h["delta_c"];
  const double         e_l
    = double(l["energy_balance_error"]) / double(l["external_work"]),
    e_h = double(h["energy_balance_error"]) / double(h["external_work"]);
  std::printf("b = 0.2 m, frictionless platens, seed 1: full lattice sigma_p "
              "%.4f MPa, delta_c %.1f um, balance %.1e of W; hybrid (band "
              "0.8 b, %d FE DOFs) sigma_p %.4f MPa (%+.2f %%), delta_c %.1f "
              "um, balance %.1e of W\n",
              sp_l / 1e6,
              dc_l * 1e6,
              e_l,
              int(hybrid["model"]["fe_dofs"]),
              sp_h / 1e6,
              100 * (sp_h / sp_l - 1),
              dc_h * 1e6,
              e_h);
  EXPECT_GT(int(hybrid["model"]["fe_dofs"]), 0);
  EXPECT_NEAR(sp_h / sp_l, 1.0, 0.03);
  EXPECT_LT(std::abs(e_h), 1e-6);
  EXPECT_LT(std::abs(e_l), 1e-6);
  EXPECT_EQ(h["class_by_s"], l["class_by_s"]);
  EXPECT_LT(dc_h, dc_l);
}

TEST(HybridGrips, RotatingHybridPeaksWithTheRotatingLattice)
{
  const nlohmann::json lattice
    = run("rotating-lattice", {"Grips/Type=rotating"});
  const nlohmann::json hybrid = run("rotating-hybrid",
                                    {"Grips/Type=rotating",
                                     "Coupling/Enabled=true",
                                     "Coupling/Lattice height=0.16",
                                     "Coupling/Overlap width=0.02",
                                     "Coupling/Far field law=elastic"});
  const auto          &l      = lattice["results"];
  const auto          &h      = hybrid["results"];
  const double         sp_l = l["sigma_p"], sp_h = h["sigma_p"];
  const double         e_l
    = double(l["energy_balance_error"]) / double(l["external_work"]),
    e_h = double(h["energy_balance_error"]) / double(h["external_work"]);
  ASSERT_TRUE(l.contains("platen_rotation_at_peak"));
  ASSERT_TRUE(h.contains("platen_rotation_at_peak"));
  const double r_l = l["platen_rotation_at_peak"]["upper"],
               r_h = h["platen_rotation_at_peak"]["upper"];
  std::printf("b = 0.2 m, rotating frictionless grips, seed 1: full lattice "
              "sigma_p %.4f MPa, upper platen at the peak %.2e rad, balance "
              "%.1e of W; hybrid (band 0.8 b) sigma_p %.4f MPa (%+.2f %%), "
              "upper platen %.2e rad, balance %.1e of W\n",
              sp_l / 1e6,
              r_l,
              e_l,
              sp_h / 1e6,
              100 * (sp_h / sp_l - 1),
              r_h,
              e_h);
  EXPECT_NEAR(sp_h / sp_l, 1.0, 0.03);
  EXPECT_LT(std::abs(e_h), 1e-6);
  EXPECT_LT(std::abs(e_l), 1e-6);
  EXPECT_NE(r_h, 0.0);
  EXPECT_EQ(h["class_by_s"], l["class_by_s"]);
}
