#include <ldemfem/time_integration/lattice_dynamics.h>
#include <ldemfem/time_integration/step_schedule.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

// How the step is organised (see also the class documentation of
// LatticeDynamics, NodePartition and doc/performance.md):
//
// - Nodes are cut into chunks of chunk_nodes consecutive nodes (the unit of
//   partial sums, fixed by the lattice, not by the number of threads) and
//   chunks into blocks (the unit the threads share). Thread t of T takes the
//   contiguous range of blocks [t nb / T, (t+1) nb / T).
// - The sorted bars of a chunk are those whose smaller node lies in it; they
//   are a contiguous range of bar ids. A bar reaches at most `span` nodes
//   ahead, and a block has at least `span` nodes, so a bar of block B ends
//   in B or in the first `span` nodes of B + 1.
// - A serial loop over the bars adds to node n first the bars of earlier
//   nodes that end at n, then n's own bars, in bar order. The threaded loop
//   does the same: the forces of block B's bars on block B + 1 are collected
//   in B's halo buffer (in bar order), block B + 1 starts its force array
//   from that halo and then runs its own bars. A node's force is final once
//   the loop has passed its own bars, so the second half kick follows each
//   chunk while its data are in cache.
// - For the first block of a thread the halo of the previous block (another
//   thread's last) is computed beforehand ("phase 1": those bars are
//   computed twice; the bilinear law is idempotent for the same strain, and
//   energies are only summed in phase 2).
// - The first half kick and drift of a chunk run when the bar loop is about
//   to reach its nodes (span nodes ahead), after its old forces were used
//   and before they are started again; only the chunks that another thread
//   or phase 1 reads are kicked first ("phase 0").
// - Threads wait for each other only where they share data: with unsorted
//   bars, ranks or followers the whole team after phase 0 and after phase 1;
//   otherwise a thread waits for its neighbours' flags (TeamFlags): before
//   phase 1 for the previous block's owner's phase 0, before its own tail
//   for the next block's owner's phase 1 (which reads the tail and updates

namespace ldemfem
{
  namespace time_integration
  {
    namespace
    {
      /// A number no force evaluation of any LatticeDynamics had before
      /// (StructuredRows::Row::generation).
      std::uint64_t
      next_generation()
      {
        static std::atomic<std::uint64_t> counter{0};
        return ++counter;
      }

      /// Seconds of a steady clock.
      double
      seconds_now()
      {
        return std::chrono::duration<double>(
                 std::chrono::steady_clock::now().time_since_epoch())
          .count();
      }

      /// Waits until @p done() holds: spinning for the first
      /// #spin_seconds (a wait between two threads that both run is a few
      /// microseconds), then yielding the core (one of them is not
      /// running: the machine is loaded or oversubscribed). Returns the
      /// seconds waited (0 if @p done() held at once).
      template <typename Done>
      double
      wait_until(const Done &done)
      {
        if (done())
          return 0.0;
        constexpr double spin_seconds = 20e-6;
        const double     since        = seconds_now();
        bool             spinning     = true;
        for (unsigned int round = 1; !done(); ++round)
          if (!spinning)
            std::this_thread::yield();
          else
          {
#if defined(__x86_64__) || defined(__i386__)
            __builtin_ia32_pause();
#endif
            if (round % 64 == 0)
              spinning = seconds_now() - since < spin_seconds;
          }
        return seconds_now() - since;
      }
    } // namespace

    void
    StepSchedule::team_forces(LatticeDynamics  &d,
                              const StepMode    mode,
                              const std::size_t t,
                              const std::size_t T)
    {
      // The dynamics' partition, ranks and arrays, under the names the
      // phases below use.
      const NodePartition    &partition         = d.partition;
      const lattice::Lattice &lattice           = d.lattice;
      const auto             &block_chunk_start = partition.block_chunk_start;
      const std::size_t       chunk_nodes       = partition.chunk_nodes;
      const std::size_t       span              = partition.span;
      const auto             &unsorted_bars     = partition.unsorted_bars;
      const auto &unsorted_entry_start     = partition.unsorted_entry_start;
      const auto &unsorted_entries         = partition.unsorted_entries;
      constexpr std::size_t unsorted_chunk = NodePartition::unsorted_chunk;
      const int             n_procs        = d.ranks.n_ranks();
      const std::size_t     my_first_block = d.ranks.first_block();
      const std::size_t     my_end_block   = d.ranks.end_block();
      std::vector<double>  &halo           = d.halo;
      auto                 &chunk_sums     = d.chunk_sums;
      auto                 &unsorted_sums  = d.unsorted_sums;
      std::vector<double>  &unsorted_force = d.unsorted_force;
      using ChunkSums                      = LatticeDynamics::ChunkSums;
      const std::size_t n_nodes            = lattice.n_nodes();
      const std::size_t nb                 = partition.n_blocks();
      double           *f                  = d.force.data();
      {
        // This thread's share of this rank's blocks (an even split if the
        // team is not the size the balance was made for).
        const double  started  = seconds_now() - team_fork_time;
        double        waited   = 0.0;
        const bool    balanced = T == balance.n_threads();
        ThreadBalance even;
        if (!balanced)
          even.reset(my_first_block, my_end_block, T);
        const ThreadBalance &split       = balanced ? balance : even;
        const std::size_t    first_block = split.first(t);
        const std::size_t    last_block  = split.first(t + 1);
        const std::size_t    c_begin     = block_chunk_start[first_block];
        const std::size_t    c_end       = block_chunk_start[last_block];
        const bool           full_step   = mode != StepMode::forces_only;
        const bool           second_kick = mode == StepMode::full_step;

        // Full step, phase 0: the first half kick and drift of the chunks
        // whose positions other threads or phase 1 read (the first span
        // nodes of this thread, the tail that phase 1 of the next thread
        // reads, the nodes of unsorted bars); the other chunks are kicked
        // in phase 2, just ahead of the bar loop, while in cache.
        std::vector<std::size_t> early;
        if (full_step && c_begin < c_end)
        {
          const std::size_t s_node = c_begin * chunk_nodes;
          if (first_block > 0)
            for (std::size_t c = c_begin;
                 c < c_end && c * chunk_nodes < s_node + span;
                 ++c)
              early.push_back(c);
          if (last_block < nb)
            for (std::size_t c = partition.tail_chunk(last_block - 1);
                 c < c_end;
                 ++c)
              early.push_back(c);
          for (std::size_t c = c_begin; c < c_end; ++c)
            if (unsorted_entry_start[c + 1] > unsorted_entry_start[c])
              early.push_back(c);
          std::sort(early.begin(), early.end());
          early.erase(std::unique(early.begin(), early.end()), early.end());
          for (const std::size_t c : early)
            d.kick_drift_chunk(c);
        }
        // Unsorted bars, ranks and followers read positions anywhere: then
        // the whole team waits for phase 0 and phase 1. Otherwise a thread
        // only depends on its two neighbours, and waits for just them
        // (wait_for()): its phase 1 reads the previous block's tail, kicked
        // in its owner's phase 0; the tail of its own last block is the
        // halo that the next block's owner computes in its phase 1 (which
        // updates the states and sums of the tail's bars, and reads the
        // tail's positions), so the tail waits for that. On two threads under
        // OMP_WAIT_POLICY=passive a barrier costs a sleep and a wake-up.
        const bool team_barrier
          = n_procs > 1 || d.dofs.has_followers() || !unsorted_bars.empty();
        if (full_step && team_barrier)
        {
#pragma omp barrier
          // MPI: the positions just moved that other ranks read, and theirs;
          // then the DOFs that follow others (every rank moves all of them:
          // they are platen nodes, which every rank's unsorted bars read).
          if (n_procs > 1 || d.dofs.has_followers())
          {
#pragma omp master
            {
              if (n_procs > 1)
                d.ranks.exchange_positions(partition, n_nodes, d.position);
              d.dofs.move_followers(d.position);
            }
#pragma omp barrier
          }
        }
        else if (!team_barrier)
          team_flags[t].kicked.store(force_generation,
                                     std::memory_order_release);
        std::size_t drift_next = c_begin; // first chunk not kicked yet
        std::size_t early_next = 0;       // next entry of early
        const auto  drift_to   = [&](const std::size_t c_stop)
        {
          for (; drift_next < c_stop; ++drift_next)
            if (early_next < early.size() && early[early_next] == drift_next)
              ++early_next;
            else
              d.kick_drift_chunk(drift_next);
        };

        // Phase 1: the halo of the block before this thread's first one.
        if (first_block < last_block && first_block > 0)
        {
          const std::size_t B = first_block - 1;
          if (!team_barrier)
            waited += wait_for(team_flags[split.owner(B)].kicked);
          const std::size_t ne
            = std::min(n_nodes, block_chunk_start[B + 1] * chunk_nodes);
          double *h_out = halo.data() + B * 3 * span;
          std::fill(h_out, h_out + 3 * span, 0.0);
          for (std::size_t c = partition.tail_chunk(B);
               c < block_chunk_start[B + 1];
               ++c)
            d.chunk_bar_loop(c, ne, h_out, false, chunk_sums[c]);
        }
        // Phase 1: the unsorted bars, then the whole team waits; or, without
        // them, this thread's neighbour only.
        const std::size_t n_unsorted_chunks = unsorted_sums.size();
        if (!team_barrier)
          team_flags[t].halo_done.store(force_generation,
                                        std::memory_order_release);
        else if (n_unsorted_chunks == 0)
        {
#pragma omp barrier
        }
        else
#pragma omp for schedule(static)
          for (std::size_t uc = 0; uc < n_unsorted_chunks; ++uc)
          {
            ChunkSums        &sums = unsorted_sums[uc];
            const std::size_t u_end
              = std::min(unsorted_bars.size(), (uc + 1) * unsorted_chunk);
            for (std::size_t u = uc * unsorted_chunk; u < u_end; ++u)
            {
              const std::size_t b  = unsorted_bars[u];
              const std::size_t a3 = 3 * std::size_t(lattice.bar_nodes[2 * b]);
              const std::size_t c3
                = 3 * std::size_t(lattice.bar_nodes[2 * b + 1]);
              const double *x  = d.position.data();
              const double  dx = x[c3] - x[a3];
              const double  dy = x[c3 + 1] - x[a3 + 1];
              const double  dz = x[c3 + 2] - x[a3 + 2];
              const double  l  = std::sqrt(dx * dx + dy * dy + dz * dz);
              const double  e  = l - lattice.rest_length(b);
              const double  t
                = d.bars.within_limit(b, e)
                    ? d.bars.fast_tension(b, b, e)
                    : d.bars.law_tension(b, b, e, sums.damaged, sums.broken);
              const double g            = t / l;
              unsorted_force[3 * u]     = g * dx;
              unsorted_force[3 * u + 1] = g * dy;
              unsorted_force[3 * u + 2] = g * dz;
            }
          } // implicit barrier: phase 1 done

        // Phase 2: the blocks of this thread in order.
        for (std::size_t B = first_block; B < last_block; ++B)
        {
          const std::size_t nb0 = block_chunk_start[B] * chunk_nodes;
          const std::size_t ne
            = std::min(n_nodes, block_chunk_start[B + 1] * chunk_nodes);
          const double *h_in
            = B > 0 ? halo.data() + (B - 1) * 3 * span : nullptr;
          double *h_out = nullptr;
          if (B + 1 < last_block)
          {
            h_out = halo.data() + B * 3 * span;
            std::fill(h_out, h_out + 3 * span, 0.0);
          }
          std::size_t initialised = nb0;
          for (std::size_t c = block_chunk_start[B];
               c < block_chunk_start[B + 1];
               ++c)
          {
            const std::size_t n0 = c * chunk_nodes;
            const std::size_t n1 = std::min(n_nodes, n0 + chunk_nodes);
            // This thread's tail: the halo of the next block's owner.
            if (!team_barrier && last_block < my_end_block
                && c == partition.tail_chunk(last_block - 1))
              waited += wait_for(team_flags[split.owner(last_block)].halo_done);
            // Kick and drift the nodes this chunk's bars reach (before their
            // forces are started again), within this thread's range.
            if (full_step)
              drift_to(
                std::min(c_end, (n1 + span + chunk_nodes - 1) / chunk_nodes));
            // Start the forces of the nodes this chunk's bars reach.
            const std::size_t reach = std::min(ne, n1 + span);
            if (reach > initialised)
            {
              std::size_t from_halo = initialised;
              if (h_in != nullptr && initialised < nb0 + span)
              {
                from_halo = std::min(reach, nb0 + span);
                std::copy(h_in + 3 * (initialised - nb0),
                          h_in + 3 * (from_halo - nb0),
                          f + 3 * initialised);
              }
              // By rows, the rows after a block's first start their sums in
              // the row kernel's buffers (StructuredRows::Row::keep_up) and
              // are written whole by it: only the first row (without a
              // halo) and the nodes after the rows are zeroed here.
              std::size_t kept_begin = reach, kept_end = reach;
              if (d.structured())
              {
                kept_begin
                  = std::min(reach, std::max(from_halo, nb0 + chunk_nodes));
                kept_end = std::max(kept_begin,
                                    std::min(reach, lattice.n_module_nodes()));
              }
              std::fill(f + 3 * from_halo,
                        f + 3 * std::min(reach, kept_begin),
                        0.0);
              std::fill(f + 3 * kept_end, f + 3 * reach, 0.0);
              initialised = reach;
            }

            ChunkSums &sums = chunk_sums[c];
            d.chunk_bar_loop(c, ne, h_out, true, sums);

            // The unsorted bars acting on these nodes, in bar order.
            for (std::size_t q = unsorted_entry_start[c];
                 q < unsorted_entry_start[c + 1];
                 ++q)
            {
              const std::size_t u    = unsorted_entries[q] / 2;
              const unsigned    side = unsorted_entries[q] % 2;
              const std::size_t node
                = lattice.bar_nodes[2 * unsorted_bars[u] + side];
              for (unsigned int d = 0; d < 3; ++d)
                if (side == 0)
                  f[3 * node + d] += unsorted_force[3 * u + d];
                else
                  f[3 * node + d] -= unsorted_force[3 * u + d];
            }

            if (second_kick)
            {
              sums.damping
                = sums.first_half
                  + d.kick_chunk(c, LatticeDynamics::KickPass::second);
            }
          }
        }
        if (full_step && balanced)
          balance.record(t, started, seconds_now() - team_fork_time, waited);
        if (t == 0)
          last_team_size = T;
        // The master waits for the others here, spinning, and so reaches the
        // region's closing barrier last: under OMP_WAIT_POLICY=passive a
        // thread that sleeps there takes 10-15 us to wake.
        if (t > 0)
          threads_done.fetch_add(1, std::memory_order_release);
        else
          wait_until(
            [&]
            { return threads_done.load(std::memory_order_acquire) + 1 >= T; });
      }
    }

    void
    StepSchedule::start(const std::size_t  first_block,
                        const std::size_t  end_block,
                        const unsigned int n_threads)
    {
      if (!balance.covers(first_block, end_block, n_threads))
        balance.reset(first_block, end_block, n_threads);
      team_fork_time = seconds_now();
      threads_done.store(0, std::memory_order_relaxed);
      force_generation = next_generation();
      if (team_flags.size() < n_threads)
        team_flags = std::vector<TeamFlags>(n_threads);
    }

    void
    StepSchedule::after_step()
    {
      if (last_team_size == balance.n_threads())
        balance.rebalance();
    }

    double
    StepSchedule::wait_for(const std::atomic<std::uint64_t> &g) const
    {
      return wait_until(
        [&] { return g.load(std::memory_order_acquire) == force_generation; });
    }
  } // namespace time_integration
} // namespace ldemfem
