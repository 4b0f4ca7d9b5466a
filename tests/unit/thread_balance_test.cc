// Tests of ThreadBalance, the split of a rank's blocks over the step's
// threads: the even split it starts from, and the split it moves to from
// recorded start delays s_t and times per block r_t, which must make
// s_t + n_t r_t equal (C = (n + sum s_t / r_t) / sum 1 / r_t,
// n_t = (C - s_t) / r_t), keep a block per thread and leave the split alone
// between rebalances. Expected numbers worked out by hand from that formula.
// That the step's results do not depend on the split is tested by
// threads_test.cc (2 and 3 threads, any block size, the balance moving).
#include <ldemfem/time_integration/thread_balance.h>

#include <gtest/gtest.h>

using ldemfem::time_integration::ThreadBalance;

namespace
{
  /// Records, for every thread, a start delay and a time per block (in
  /// seconds) over its present blocks, then calls rebalance(); @p steps
  /// times.
  void
  run_steps(ThreadBalance             &balance,
            const std::vector<double> &delay,
            const std::vector<double> &per_block,
            const unsigned int         steps)
  {
    for (unsigned int s = 0; s < steps; ++s)
    {
      for (unsigned int t = 0; t < balance.n_threads(); ++t)
      {
        const double blocks
          = static_cast<double>(balance.first(t + 1) - balance.first(t));
        // Thread 0 waits five blocks' time for the others: not work.
        const double waited = t == 0 ? 5.0 * per_block[0] : 0.0;
        balance.record(t,
                       delay[t],
                       delay[t] + blocks * per_block[t] + waited,
                       waited);
      }
      balance.rebalance();
    }
  }

  std::vector<std::size_t>
  split_of(const ThreadBalance &balance)
  {
    std::vector<std::size_t> s;
    for (unsigned int t = 0; t <= balance.n_threads(); ++t)
      s.push_back(balance.first(t));
    return s;
  }
} // namespace

TEST(ThreadBalance, StartsEvenAndKnowsTheOwnerOfEveryBlock)
{
  ThreadBalance balance;
  EXPECT_EQ(balance.n_threads(), 0u);
  balance.reset(10, 40, 3);
  EXPECT_TRUE(balance.covers(10, 40, 3));
  EXPECT_FALSE(balance.covers(10, 40, 2));
  EXPECT_FALSE(balance.covers(0, 40, 3));
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{10, 20, 30, 40}));
  // 7 blocks over 3 threads: t n / T = 0, 2, 4, 7.
  balance.reset(0, 7, 3);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{0, 2, 4, 7}));
  for (std::size_t b = 0; b < 7; ++b)
  {
    const unsigned int t = balance.owner(b);
    EXPECT_LE(balance.first(t), b);
    EXPECT_LT(b, balance.first(t + 1));
  }
}

TEST(ThreadBalance, GivesTheSlowThreadFewerBlocks)
{
  // r = (1, 2) ms per block, no delays, 30 blocks: C = 30 / (1 + 1/2) = 20,
  // so thread 0 takes 20 blocks and thread 1 10.
  ThreadBalance balance;
  balance.reset(0, 30, 2);
  run_steps(balance, {0.0, 0.0}, {1e-3, 2e-3}, ThreadBalance::interval - 1);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{0, 15, 30}))
    << "moved before " << ThreadBalance::interval << " steps";
  run_steps(balance, {0.0, 0.0}, {1e-3, 2e-3}, 1);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{0, 20, 30}));
  // The measurements are per block: the split stays where it is.
  run_steps(balance, {0.0, 0.0}, {1e-3, 2e-3}, 4 * ThreadBalance::interval);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{0, 20, 30}));
}

TEST(ThreadBalance, GivesTheLateThreadFewerBlocks)
{
  // s = (0, 10) ms, r = 1 ms per block, 30 blocks: C = (30 + 10) / 2 = 20.
  ThreadBalance balance;
  balance.reset(0, 30, 2);
  run_steps(balance, {0.0, 10e-3}, {1e-3, 1e-3}, ThreadBalance::interval);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{0, 20, 30}));
  // Three threads, the middle one late by 6 ms: C = (30 + 6) / 3 = 12, so
  // 12, 6 and 12 blocks.
  balance.reset(0, 30, 3);
  run_steps(balance, {0.0, 6e-3, 0.0}, {1e-3, 1e-3, 1e-3}, 1);
  run_steps(balance,
            {0.0, 6e-3, 0.0},
            {1e-3, 1e-3, 1e-3},
            ThreadBalance::interval - 1);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{0, 12, 18, 30}));
}

TEST(ThreadBalance, KeepsABlockForEveryThread)
{
  // Thread 1 a thousand times slower: its share (C - s) / r rounds to 0,
  // but it keeps one block.
  ThreadBalance balance;
  balance.reset(5, 15, 2);
  run_steps(balance, {0.0, 0.0}, {1e-3, 1.0}, ThreadBalance::interval);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{5, 14, 15}));
  // A clock that did not move (zero times): the split stays.
  balance.reset(0, 10, 2);
  run_steps(balance, {0.0, 0.0}, {0.0, 0.0}, ThreadBalance::interval);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{0, 5, 10}));
  // One thread: nothing to balance.
  balance.reset(0, 10, 1);
  run_steps(balance, {0.0}, {1e-3}, ThreadBalance::interval);
  EXPECT_EQ(split_of(balance), (std::vector<std::size_t>{0, 10}));
}
