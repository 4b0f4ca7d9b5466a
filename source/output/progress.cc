#include <ldemfem/output/progress.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace ldemfem
{
  namespace output
  {
    ProgressReporter::ProgressReporter(const bool   quiet,
                                       const double interval,
                                       std::FILE   *out)
      : quiet(quiet)
      , terminal(isatty(fileno(out)) != 0)
      , interval(terminal ? interval : std::max(30.0, interval))
      , out(out)
      , last_time(Clock::now())
    {
    }

    void
    ProgressReporter::start_at(const std::size_t step,
                               const double      displacement)
    {
      last_time         = Clock::now();
      last_step         = step;
      last_displacement = displacement;
    }

    bool
    ProgressReporter::due() const
    {
      return !quiet
             && std::chrono::duration<double>(Clock::now() - last_time).count()
                  >= interval;
    }

    void
    ProgressReporter::report(const ProgressState &state, const bool force)
    {
      if (quiet || !(force || due()))
        return;
      const Clock::time_point now = Clock::now();
      const double            wall
        = std::chrono::duration<double>(now - last_time).count();
      double steps_per_second = std::nan("");
      double seconds_left     = std::nan("");
      if (have_last && wall > 0.0 && state.step > last_step)
      {
        steps_per_second  = (state.step - last_step) / wall;
        const double rate = (state.displacement - last_displacement) / wall;
        if (rate > 0.0
            && state.expected_final_displacement > state.displacement)
          seconds_left
            = (state.expected_final_displacement - state.displacement) / rate;
      }
      last_time         = now;
      last_step         = state.step;
      last_displacement = state.displacement;
      have_last         = true;

      char speed[32] = "-";
      if (std::isfinite(steps_per_second))
        std::snprintf(speed, sizeof(speed), "%.3g", steps_per_second);
      char line[256];
      std::snprintf(line,
                    sizeof(line),
                    "step %zu  u %.4g um  stress %.4g MPa  peak %.4g MPa  "
                    "broken %zu  %s steps/s  left ~%s",
                    state.step,
                    state.displacement * 1e6,
                    state.stress * 1e-6,
                    state.peak * 1e-6,
                    state.broken_bars,
                    speed,
                    format_duration(seconds_left).c_str());
      if (terminal)
      {
        std::fprintf(out, "\r%s\033[K", line);
        line_open = true;
      }
      else
        std::fprintf(out, "%s\n", line);
      std::fflush(out);
    }

    void
    ProgressReporter::finish()
    {
      if (line_open)
      {
        std::fprintf(out, "\n");
        std::fflush(out);
        line_open = false;
      }
    }

    std::string
    format_duration(const double seconds)
    {
      if (!(seconds >= 0.0) || !std::isfinite(seconds))
        return "?";
      const long long s = std::llround(seconds);
      char            text[32];
      if (s >= 3600)
        std::snprintf(
          text, sizeof(text), "%lldh%02lldm", s / 3600, s / 60 % 60);
      else if (s >= 60)
        std::snprintf(text, sizeof(text), "%lldm%02llds", s / 60, s % 60);
      else
        std::snprintf(text, sizeof(text), "%llds", s);
      return text;
    }
  } // namespace output
} // namespace ldemfem
