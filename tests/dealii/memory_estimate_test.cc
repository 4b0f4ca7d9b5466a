/**
 * @file
 * The memory estimate made before a model is built (core/memory_estimate.h,
 * doc/performance.md "Memory held"): its node and bar counts are those of
 * the lattice the model builds, and its bytes the per-bar and per-node
 * figures (tests/runs/dry_run_counts.sh checks them against the resident
 * memory of real set-ups); a hybrid counts its band only; check_memory()
 * refuses a model larger than what is available, in one message that gives
 * both, and checks nothing when the available memory is unknown.
 */

#include <ldemfem/core/memory_estimate.h>
#include <ldemfem/model/model.h>

#include <gtest/gtest.h>

#include <string>

namespace
{
  using ldemfem::MemoryEstimate;
  using ldemfem::Parameters;

  Parameters
  prism(const double width, const double height, const double thickness)
  {
    Parameters prm;
    prm.specimen.width     = width;
    prm.specimen.height    = height;
    prm.specimen.thickness = thickness;
    return prm;
  }
} // namespace

TEST(MemoryEstimate, CountsAreThoseOfTheBuiltLattice)
{
  for (const auto &[w, h, t] : {std::tuple{0.05, 0.05, 0.005},
                                std::tuple{0.1, 0.05, 0.005},
                                std::tuple{0.03, 0.04, 0.015}})
  {
    const Parameters     prm   = prism(w, h, t);
    const auto           model = ldemfem::model::make_model(prm);
    const MemoryEstimate e     = ldemfem::estimate_memory(prm);
    EXPECT_EQ(e.nodes, model->lattice().n_module_nodes())
      << w << " " << h << " " << t;
    EXPECT_EQ(e.bars, model->lattice().n_module_bars())
      << w << " " << h << " " << t;
    EXPECT_EQ(e.model_bytes,
              MemoryEstimate::bytes_per_bar * e.bars
                + MemoryEstimate::bytes_per_node * e.nodes);
  }
  // doc/model.md §1: the paper's largest specimen, 700x700x1 modules.
  const MemoryEstimate large = ldemfem::estimate_memory(prism(3.5, 3.5, 0.005));
  EXPECT_EQ(large.nodes, 1472802u);
  EXPECT_EQ(large.bars, 7352801u);
}

TEST(MemoryEstimate, HybridCountsItsBand)
{
  Parameters prm              = prism(1.0, 1.0, 0.005);
  prm.coupling.enabled        = true;
  prm.coupling.lattice_height = 0.2;
  const MemoryEstimate band   = ldemfem::estimate_memory(prm);
  const MemoryEstimate slab = ldemfem::estimate_memory(prism(1.0, 0.2, 0.005));
  EXPECT_EQ(band.bars, slab.bars);
  EXPECT_EQ(band.nodes, slab.nodes);
  // The automatic band (Lattice height = 0) at b = 1 m: 0.2 b, the same.
  prm.coupling.lattice_height    = 0.0;
  const MemoryEstimate automatic = ldemfem::estimate_memory(prm);
  EXPECT_EQ(automatic.bars, slab.bars);
  // Below 40 modules of height the whole specimen is lattice.
  Parameters small           = prism(0.1, 0.1, 0.005);
  small.coupling.enabled     = true;
  const MemoryEstimate whole = ldemfem::estimate_memory(small);
  EXPECT_EQ(whole.bars, ldemfem::estimate_memory(prism(0.1, 0.1, 0.005)).bars);
}

TEST(MemoryEstimate, CheckRefusesWhatWillNotFit)
{
  const Parameters     prm      = prism(1.0, 1.0, 0.005);
  const MemoryEstimate e        = ldemfem::estimate_memory(prm);
  const std::size_t    resident = 100u << 20;
  EXPECT_NO_THROW(
    ldemfem::check_memory(prm, resident, resident + e.model_bytes));
  EXPECT_NO_THROW(ldemfem::check_memory(prm, resident, 0)); // unknown
  try
  {
    ldemfem::check_memory(prm, resident, resident + e.model_bytes - 1);
    ADD_FAILURE() << "a model 1 byte too large was accepted";
  }
  catch (const ldemfem::InputError &error)
  {
    const std::string what = error.what();
    EXPECT_NE(what.find("will not fit in memory"), std::string::npos) << what;
    EXPECT_NE(what.find("(120802 nodes, 600801 bars)"), std::string::npos)
      << what;
    EXPECT_NE(what.find("is available to each rank"), std::string::npos)
      << what;
  }
}
