#ifndef ldemfem_time_integration_step_schedule_h
#define ldemfem_time_integration_step_schedule_h

#include <ldemfem/time_integration/thread_balance.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    class LatticeDynamics;

    /// What StepSchedule::team_forces() does besides the forces.
    enum class StepMode
    {
      /// Forces only.
      forces_only,
      /// The whole step: first half kick and drift (driven DOFs to their
      /// targets), forces, second half kick.
      full_step,
      /// The same without the second half kick
      /// (LatticeDynamics::step_deferred()).
      deferred_step
    };

    /**
     * The thread schedule of LatticeDynamics's step: which thread of the
     * step's one OpenMP team computes which blocks of the node partition, in
     * which phases, and where it waits for which other thread (see "How the
     * step is organised" in step_schedule.cc and doc/performance.md).
     *
     * Threads take runs of consecutive blocks, split by ThreadBalance so
     * that they finish together. They wait for each other at the fork and
     * the join of the step's parallel region; in between only for their
     * neighbours (flags, spinning 20 us and then yielding), or, with
     * unsorted bars, ranks or followers, at two team barriers. The split
     * decides which thread computes what, never what is computed or in
     * which order.
     */
    class StepSchedule
    {
    public:
      /// A new force evaluation of the blocks [@p first_block,
      /// @p end_block) by @p n_threads threads: a new generation, flags for
      /// each thread, the balance for these blocks and threads, the fork
      /// time. Called before the parallel region.
      void start(const std::size_t  first_block,
                 const std::size_t  end_block,
                 const unsigned int n_threads);

      /**
       * The forces of @p dynamics (and with StepMode::full_step or
       * StepMode::deferred_step the rest of the step) by thread @p t of a
       * team of @p T inside a parallel region; all threads of the team must
       * call it. The partial sums go to the dynamics' chunk sums.
       */
      void team_forces(LatticeDynamics  &dynamics,
                       const StepMode    mode,
                       const std::size_t t,
                       const std::size_t T);

      /// After the parallel region of a step: move the split between the
      /// threads (ThreadBalance::rebalance()) if the team was the size it
      /// was made for.
      void after_step();

      /// The force evaluation in progress (StructuredRows::Row::generation).
      std::uint64_t
      generation() const
      {
        return force_generation;
      }

    private:
      /// Waits (spinning, then yielding) until @p flag holds this force
      /// evaluation's generation; returns the seconds waited (0 if it did
      /// at once).
      double wait_for(const std::atomic<std::uint64_t> &flag) const;

      /// The force evaluation in progress.
      std::uint64_t force_generation = 0;
      /// One per thread of the step's team, on its own cache line: the
      /// generation whose phase 0 (the early first half kicks) and phase 1
      /// (the halo of the previous block) the thread has finished.
      struct alignas(64) TeamFlags
      {
        std::atomic<std::uint64_t> kicked{0}, halo_done{0};
      };
      std::vector<TeamFlags> team_flags;
      /// The threads other than the master that have finished this force
      /// evaluation's work.
      std::atomic<std::size_t> threads_done{0};
      /// Which thread takes which blocks, moved between steps so that the
      /// threads finish together.
      ThreadBalance balance;
      /// When this force evaluation's team was forked (seconds of a steady
      /// clock), for ThreadBalance::record().
      double team_fork_time = 0.0;
      /// The number of threads of the last team (OpenMP may give fewer than
      /// asked for: then the blocks are split evenly and not rebalanced).
      std::size_t last_team_size = 0;
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
