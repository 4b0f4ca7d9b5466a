// Tests of the lattice step shared among MPI ranks (LatticeDynamics::
// set_communicator(), doc/performance.md): the small lattices of
// tests/unit/threads_test.cc, pulled until bars damage and break, give on
// every number of ranks (ctest runs this on 1, 2 and 3) bit for bit the
// positions, velocities, forces, damage histories, reaction history,
// energies and bar counts of the same run on one rank without MPI, also with
// two threads per rank, with the platen links (the bars every rank
// computes) and with frictionless grips (platen nodes that follow their
// links). Expected numbers: none but the one-rank run itself.
#include "pulled_lattice.h"

using namespace pulled_lattice;

namespace
{
  int
  world_size()
  {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }
} // namespace

class Ranks : public ::testing::TestWithParam<bool>
{
};

TEST_P(Ranks, SameBitsAsOneRankWithoutMpi)
{
  // 24x24x1: 7 blocks of four rows; 12x12x1 with blocks of 48 nodes: 11.
  for (const auto &[n, block] : {std::pair<unsigned int, std::size_t>{24, 0},
                                 std::pair<unsigned int, std::size_t>{12, 48}})
  {
    const lattice::Lattice lat(grid(n), nu, rho, GetParam());
    const unsigned int     n_steps = 800;
    // Without MPI, and the same on the ranks of MPI_COMM_WORLD.
    const Pull    alone_pull = Pull(n_steps).blocks(block);
    const Pull    shared     = Pull(alone_pull).on(MPI_COMM_WORLD);
    const Outcome alone      = run(lat, alone_pull);
    SCOPED_TRACE(std::to_string(n) + "x" + std::to_string(n) + "x1 on "
                 + std::to_string(world_size()) + " ranks");
    // The run must exercise the law: softening and broken bars.
    EXPECT_GT(alone.counts.damaged, 10u);
    EXPECT_GT(alone.counts.broken, 10u);
    for (const unsigned int n_threads : {1u, 2u})
    {
      SCOPED_TRACE(std::to_string(n_threads) + " threads per rank");
      expect_identical(alone, run(lat, Pull(shared).threads(n_threads)), true);
    }
    // Frictionless platens: the platen nodes follow their links' centres.
    const Outcome sliding = run(lat, Pull(alone_pull).frictionless());
    EXPECT_GT(sliding.counts.broken, 10u);
    SCOPED_TRACE("frictionless grips, 2 threads per rank");
    expect_identical(sliding,
                     run(lat, Pull(shared).threads(2).frictionless()),
                     true);
    // The second half kicks deferred to the next step (the simulator's way).
    expect_identical(sliding,
                     run(lat,
                         Pull(shared).threads(2).frictionless().deferred()),
                     true);
    // Rotating grips: the platens' moments summed over the ranks.
    const Outcome tilting = run(lat, Pull(alone_pull).rotating());
    EXPECT_GT(tilting.counts.broken, 10u);
    EXPECT_NE(tilting.platens[0], 0.0);
    SCOPED_TRACE("rotating grips, 2 threads per rank");
    expect_identical(tilting,
                     run(lat, Pull(shared).threads(2).rotating()),
                     true);
    expect_identical(tilting,
                     run(lat, Pull(shared).rotating().deferred()),
                     true);
  }
}

INSTANTIATE_TEST_SUITE_P(PlatenLinks,
                         Ranks,
                         ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool> &info) {
                           return info.param ? "with_platen_links"
                                             : "module_lattice";
                         });

TEST(Ranks, RefusesMoreRanksThanBlocksAndStaysUsable)
{
  // 4x4x1 in one block of nodes.
  const lattice::Lattice lat(grid(4), nu, rho);
  std::vector<double>    eps_p, eps_r;
  strengths(lat, eps_p, eps_r);
  LatticeDynamics dyn(lat, E, eps_p, eps_r);
  dyn.set_block_size(lat.n_nodes());
  ASSERT_EQ(dyn.n_blocks(), 1u);
  if (world_size() == 1)
  {
    dyn.set_communicator(MPI_COMM_WORLD);
    EXPECT_EQ(dyn.n_ranks(), 1u);
    return;
  }
  EXPECT_THROW(dyn.set_communicator(MPI_COMM_WORLD), std::invalid_argument);
  EXPECT_EQ(dyn.n_ranks(), 1u);
  EXPECT_EQ(dyn.owned_nodes().second, lat.n_nodes());
}

int
main(int argc, char **argv)
{
  // Threads within a rank: only the master thread calls MPI.
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // One report: rank 0's (every rank checks the same things).
  if (rank != 0)
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
      ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  const int result = RUN_ALL_TESTS();
  int       worst  = result;
  MPI_Allreduce(&result, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
