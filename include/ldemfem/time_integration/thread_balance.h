#ifndef ldemfem_time_integration_thread_balance_h
#define ldemfem_time_integration_thread_balance_h

#include <cstddef>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * The split of a rank's blocks over the threads of the step's team,
     * moved between steps so that the threads finish together.
     *
     * Thread t takes the blocks [first(t), first(t + 1)). During each step
     * every thread records when it started and finished, in seconds after
     * the team was forked (record()); rebalance() smooths each thread's
     * start delay \f$s_t\f$ and time per block \f$r_t\f$ over the steps
     * (exponential average, weight #smoothing per step) and, every
     * #interval steps, splits the \f$n\f$ blocks so that every thread would
     * finish at the same time \f$C = s_t + n_t r_t\f$:
     * \f[
     *   C = \frac{n + \sum_t s_t / r_t}{\sum_t 1 / r_t}, \qquad
     *   n_t = \frac{C - s_t}{r_t},
     * \f]
     * rounded cumulatively, at least one block each. On a machine whose
     * cores differ in speed or are shared, or where the thread that is woken
     * last starts late, this takes work from the slow or late thread.
     *
     * The split decides which thread computes what, never what is computed
     * or in which order: LatticeDynamics's results are the same bits for
     * any split (tests/unit/threads_test.cc).
     */
    class ThreadBalance
    {
    public:
      /// Steps between two splits.
      static constexpr unsigned int interval = 8;
      /// Weight of the last step in the smoothed delays and times per block.
      static constexpr double smoothing = 0.25;

      /// Blocks [@p first_block, @p end_block) split evenly over @p n_threads
      /// threads (block b to thread t where t n / T <= b - first_block
      /// < (t + 1) n / T); the measurements forgotten.
      void reset(std::size_t  first_block,
                 std::size_t  end_block,
                 unsigned int n_threads);

      /// Whether reset() was last called with these arguments.
      bool covers(std::size_t  first_block,
                  std::size_t  end_block,
                  unsigned int n_threads) const;

      /// The number of threads of the split (0 before reset()).
      unsigned int n_threads() const;

      /// The first block of thread @p t; first(n_threads()) is the end.
      std::size_t first(unsigned int t) const;

      /// The thread that takes @p block.
      unsigned int owner(std::size_t block) const;

      /// Thread @p t of this step started @p start and finished @p finish
      /// seconds after the team was forked, of which it spent @p waited
      /// waiting for other threads (not counted as work). Each thread writes
      /// only its own entry, so the team's threads may call it at once.
      void record(unsigned int t, double start, double finish, double waited);

      /// After a step whose threads all called record(): the smoothed
      /// measurements updated and, every #interval steps, the split moved.
      void rebalance();

    private:
      std::vector<std::size_t> split;
      std::vector<double>      start, work;
      std::vector<double>      delay, per_block;
      unsigned int             steps    = 0;
      bool                     measured = false;
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
