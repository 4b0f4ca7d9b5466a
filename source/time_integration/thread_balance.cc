#include <ldemfem/time_integration/thread_balance.h>

#include <algorithm>
#include <cmath>

namespace ldemfem
{
  namespace time_integration
  {
    void
    ThreadBalance::reset(const std::size_t  first_block,
                         const std::size_t  end_block,
                         const unsigned int n_threads)
    {
      const std::size_t n = end_block - first_block;
      split.resize(n_threads + 1);
      for (unsigned int t = 0; t <= n_threads; ++t)
        split[t] = first_block + t * n / n_threads;
      start.assign(n_threads, 0.0);
      work.assign(n_threads, 0.0);
      delay.assign(n_threads, 0.0);
      per_block.assign(n_threads, 0.0);
      steps    = 0;
      measured = false;
    }

    bool
    ThreadBalance::covers(const std::size_t  first_block,
                          const std::size_t  end_block,
                          const unsigned int n_threads) const
    {
      return split.size() == n_threads + 1 && split.front() == first_block
             && split.back() == end_block;
    }

    unsigned int
    ThreadBalance::n_threads() const
    {
      return split.empty() ? 0 : static_cast<unsigned int>(split.size() - 1);
    }

    std::size_t
    ThreadBalance::first(const unsigned int t) const
    {
      return split[t];
    }

    unsigned int
    ThreadBalance::owner(const std::size_t block) const
    {
      return static_cast<unsigned int>(
        std::upper_bound(split.begin() + 1, split.end() - 1, block)
        - (split.begin() + 1));
    }

    void
    ThreadBalance::record(const unsigned int t,
                          const double       start_time,
                          const double       finish_time,
                          const double       waited)
    {
      start[t] = start_time;
      work[t]  = finish_time - start_time - waited;
    }

    void
    ThreadBalance::rebalance()
    {
      const unsigned int T = n_threads();
      const std::size_t  n = split.back() - split.front();
      if (T < 2 || n < T)
        return;
      // Smoothed start delays and times per block (the first step's taken
      // as they are).
      for (unsigned int t = 0; t < T; ++t)
      {
        const double s = std::max(0.0, start[t]);
        const double r = std::max(0.0, work[t])
                         / static_cast<double>(split[t + 1] - split[t]);
        const double w = measured ? smoothing : 1.0;
        delay[t] += w * (s - delay[t]);
        per_block[t] += w * (r - per_block[t]);
      }
      measured = true;
      if (++steps % interval != 0)
        return;
      for (unsigned int t = 0; t < T; ++t)
        if (!(per_block[t] > 0.0) || !std::isfinite(per_block[t] + delay[t]))
          return; // a clock that did not move: keep the split
      // C = (n + sum s/r) / sum 1/r; thread t's share (C - s_t) / r_t.
      double sum_inverse = 0.0, sum_delay = 0.0;
      for (unsigned int t = 0; t < T; ++t)
      {
        sum_inverse += 1.0 / per_block[t];
        sum_delay += delay[t] / per_block[t];
      }
      const double C = (static_cast<double>(n) + sum_delay) / sum_inverse;
      // Cumulative rounding, at least one block per thread.
      std::vector<std::size_t> next(T + 1);
      next[0]       = split.front();
      double wanted = 0.0;
      for (unsigned int t = 0; t < T; ++t)
      {
        wanted += std::max(0.0, (C - delay[t]) / per_block[t]);
        const std::size_t lowest  = next[t] + 1;
        const std::size_t highest = split.back() - (T - 1 - t);
        const std::size_t at
          = split.front() + static_cast<std::size_t>(std::llround(wanted));
        next[t + 1]
          = t + 1 == T ? split.back() : std::clamp(at, lowest, highest);
      }
      split = next;
    }
  } // namespace time_integration
} // namespace ldemfem
