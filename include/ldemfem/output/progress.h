#ifndef ldemfem_output_progress_h
#define ldemfem_output_progress_h

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace ldemfem
{
  namespace output
  {
    /// The numbers of one progress report of a run (SI units).
    struct ProgressState
    {
      /// Steps taken.
      std::size_t step = 0;
      /// Displacement of the pulled grip [m].
      double displacement = 0.0;
      /// Mean vertical stress at the lower support [Pa].
      double stress = 0.0;
      /// Largest stress so far [Pa].
      double peak = 0.0;
      /// Bars broken so far.
      std::size_t broken_bars = 0;
      /// Displacement at which the run is expected to end [m] (the final
      /// displacement, or the estimate of Simulator's
      /// expected_final_displacement()); the time left is extrapolated to it.
      double expected_final_displacement = 0.0;
    };

    /**
     * Progress of a long run on standard output.
     *
     * On a terminal: one line, rewritten in place (carriage return and
     * "erase to end of line") at most every @p interval seconds of wall time.
     * Otherwise (a log file, a pipe): a plain line at most every
     * max(30 s, interval), so that logs stay short. Quiet: nothing.
     *
     * Speed is the number of steps per second of wall time since the
     * previous report (or since construction). The time left is
     * \f$(u_{end} - u) / \dot u_{wall}\f$ with \f$\dot u_{wall}\f$ the
     * displacement per second of wall time since the previous report and
     * \f$u_{end}\f$ the expected final displacement ("?" once it is passed).
     */
    class ProgressReporter
    {
    public:
      /// Report to @p out (standard output by default).
      ProgressReporter(const bool   quiet,
                       const double interval,
                       std::FILE   *out = stdout);

      /// Count speed and time left from step @p step at displacement
      /// @p displacement [m] now (e.g. where a restart begins).
      void start_at(const std::size_t step, const double displacement);

      /// Whether a report is due now (cheap: one clock read).
      bool due() const;

      /// Report @p state if due() (or always, with @p force).
      void report(const ProgressState &state, const bool force = false);

      /// End the line in place on a terminal (before other output).
      void finish();

      /// Whether the reports go to a terminal.
      bool
      on_terminal() const
      {
        return terminal;
      }

    private:
      using Clock = std::chrono::steady_clock;

      bool              quiet;
      bool              terminal;
      double            interval;
      std::FILE        *out;
      bool              line_open = false;
      Clock::time_point last_time;
      std::size_t       last_step         = 0;
      double            last_displacement = 0.0;
      bool              have_last         = true;
    };

    /// @p seconds as "1h02m", "3m05s" or "12s"; "?" if negative or not
    /// finite.
    std::string format_duration(const double seconds);
  } // namespace output
} // namespace ldemfem

#endif
