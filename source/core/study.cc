/**
 * @file
 * A study in one command (doc/interface.md, `subsection Study`): every size and
 * realization in its own directory, then study.csv and the study's figures.
 */

#include <ldemfem/core/simulator.h>
#include <ldemfem/core/study.h>
#include <ldemfem/output/files.h>
#include <ldemfem/output/plots.h>
#include <ldemfem/postprocess/brittleness.h>
#include <ldemfem/postprocess/brittleness_bounds.h>

#include <mpi.h>
#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

namespace ldemfem
{
  namespace
  {
    /// The shortest text of @p x with up to 10 significant digits (for
    /// directory names: 0.05 -> "0.05").
    std::string
    short_number(const double x)
    {
      char text[64];
      std::snprintf(text, sizeof(text), "%.10g", x);
      return text;
    }

    std::string
    parameters_text(const Parameters &prm)
    {
      std::ostringstream out;
      write_parameters(prm, out);
      return out.str();
    }

    /// Mean and coefficient of variation (sample standard deviation, n - 1,
    /// over the mean; 0 for one value).
    std::pair<double, double>
    mean_cv(const std::vector<double> &x)
    {
      double sum = 0;
      for (const double v : x)
        sum += v;
      const double mean = sum / x.size();
      if (x.size() < 2)
        return {mean, 0.0};
      double squares = 0;
      for (const double v : x)
        squares += (v - mean) * (v - mean);
      return {mean, std::sqrt(squares / (x.size() - 1)) / mean};
    }

    double
    number(const nlohmann::json &value)
    {
      return value.is_number() ? value.get<double>()
                               : std::numeric_limits<double>::quiet_NaN();
    }
  } // namespace

  bool
  read_finished_run(const std::string &directory, FinishedRunResults &results)
  {
    std::ifstream in(directory + "/summary.json");
    if (!in)
      return false;
    nlohmann::json summary;
    try
    {
      in >> summary;
    }
    catch (const std::exception &)
    {
      return false;
    }
    if (!summary.contains("results") || !summary["results"].is_object())
      return false;
    const auto &r = summary["results"];
    results       = {number(r.value("sigma_p", nlohmann::json())),
                     number(r.value("delta_c", nlohmann::json())),
                     number(r.value("delta_u", nlohmann::json())),
                     number(r.value("delta_50", nlohmann::json()))};
    return true;
  }

  bool
  has_checkpoint(const std::string &directory)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(directory, ec))
      return false;
    for (const auto &entry : fs::directory_iterator(directory, ec))
    {
      const std::string name = entry.path().filename().string();
      if (name.rfind("checkpoint-", 0) == 0
          && entry.path().extension() == ".h5")
        return true;
    }
    return false;
  }

  /// The first parameter whose value differs between the .prm texts @p a
  /// and @p b (both written by write_parameters(), so their lines
  /// correspond), as "Subsection/Name = A (now B)"; "" if they are equal.
  std::string
  parameter_difference(const std::string &a, const std::string &b)
  {
    const auto trim = [](const std::string &line)
    {
      const auto begin = line.find_first_not_of(" \t");
      const auto end   = line.find_last_not_of(" \t\r");
      return begin == std::string::npos ? std::string()
                                        : line.substr(begin, end - begin + 1);
    };
    std::istringstream       in_a(a), in_b(b);
    std::string              line_a, line_b;
    std::vector<std::string> path;
    while (true)
    {
      const bool more_a = static_cast<bool>(std::getline(in_a, line_a));
      const bool more_b = static_cast<bool>(std::getline(in_b, line_b));
      if (!more_a && !more_b)
        return "";
      const std::string ta = trim(line_a), tb = trim(line_b);
      if (!more_a || !more_b || ta != tb)
      {
        std::string where;
        for (const auto &p : path)
          where += p + "/";
        const auto value = [&trim](const std::string &line)
        {
          const auto        equal = line.find('=');
          const std::string v
            = equal == std::string::npos ? line : line.substr(equal + 1);
          return " " + trim(v.substr(0, v.find('#')));
        };
        const auto equal = ta.find('=');
        if (ta.rfind("set ", 0) == 0 && equal != std::string::npos
            && tb.rfind("set ", 0) == 0)
          return where + trim(ta.substr(4, equal - 4)) + " =" + value(ta)
                 + " (now" + value(tb) + ")";
        return ta + " (now " + tb + ")";
      }
      if (ta.rfind("subsection ", 0) == 0)
        path.push_back(trim(ta.substr(11)));
      else if (ta == "end" && !path.empty())
        path.pop_back();
    }
  }

  bool
  is_study(const Parameters &prm)
  {
    return !prm.study.sizes.empty() || prm.study.realizations > 1
           || !prm.study.vary.empty();
  }

  std::string
  variant_directory(const std::string &value)
  {
    std::string name;
    bool        gap = false;
    for (const char c : value)
      if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+'
          || c == '-')
      {
        if (gap && !name.empty())
          name += '_';
        name += c;
        gap = false;
      }
      else
        gap = true;
    return name.empty() ? "_" : name;
  }

  std::vector<StudyRun>
  study_runs(const Parameters &prm)
  {
    // The variants: (value, parameters with Vary set to it).
    std::vector<std::pair<std::string, Parameters>> variants;
    if (prm.study.vary.empty())
      variants.emplace_back("", prm);
    else
      for (const std::string &value : prm.study.value_list())
      {
        try
        {
          variants.emplace_back(value,
                                read_parameters_text(parameters_text(prm),
                                                     "Study/Values",
                                                     {prm.study.vary + "="
                                                      + value}));
        }
        catch (const InputError &e)
        {
          throw InputError("Study/Values entry \"" + value + "\" of "
                           + "Study/Vary = " + prm.study.vary + ": "
                           + e.what());
        }
      }

    std::vector<StudyRun> runs;
    for (const auto &[value, vp] : variants)
    {
      const std::string series
        = prm.output_directory
          + (value.empty() ? "" : "/" + variant_directory(value));
      std::vector<double> sizes = vp.study.sizes;
      if (sizes.empty())
        sizes.push_back(vp.specimen.width);
      for (const double b : sizes)
        for (unsigned int r = 0; r < vp.study.realizations; ++r)
        {
          StudyRun    run{b, vp.random_seed + r, vp, value, series};
          Parameters &p     = run.prm;
          p.specimen.width  = b;
          p.specimen.height = vp.study.slenderness * b;
          if (vp.study.sizes.empty())
            p.specimen.height = vp.specimen.height;
          p.specimen.thickness = vp.study.thickness > 0
                                   ? vp.study.thickness
                                   : vp.lattice.module_size;
          if (vp.study.sizes.empty() && vp.study.thickness == 0)
            p.specimen.thickness = vp.specimen.thickness;
          p.random_seed      = run.seed;
          p.study            = StudyParameters();
          p.output_directory = series + "/b" + short_number(b) + "/seed"
                               + std::to_string(run.seed);
          try
          {
            check_parameters(p);
          }
          catch (const InputError &e)
          {
            throw InputError(
              (value.empty() ? std::string()
                             : "Study/Values entry \"" + value + "\", ")
              + "Study/Sizes entry " + short_number(b) + " m: " + e.what());
          }
          runs.push_back(run);
        }
    }
    return runs;
  }

  void
  dry_run_study(const Parameters &prm, const RunOptions &options)
  {
    const std::vector<StudyRun> runs = study_runs(prm);
    for (std::size_t i = 0; i < runs.size(); i += prm.study.realizations)
    {
      if (!options.quiet && is_root_process())
        std::printf("study: b = %s m (%u realizations): ",
                    short_number(runs[i].size).c_str(),
                    prm.study.realizations);
      std::fflush(stdout);
      Simulator simulator(runs[i].prm, options);
      simulator.dry_run();
    }
  }

  namespace
  {
    /// What a series (one variant's sizes x seeds) gives for the bounds of
    /// s: its points by the means, and each seed's own.
    struct SeriesResult
    {
      std::size_t                                        n_runs = 0;
      std::vector<postprocess::SeriesPoint>              mean;
      std::vector<std::vector<postprocess::SeriesPoint>> seed;
    };

    /// Sample standard deviation of the finite values of @p x, and how many
    /// there are (NaN and 0 if none; sd NaN for one).
    struct FiniteStatistics
    {
      double      sd;
      std::size_t n;
    };

    FiniteStatistics
    finite_statistics(const std::vector<double> &x)
    {
      const double        nan = std::numeric_limits<double>::quiet_NaN();
      std::vector<double> v;
      for (const double value : x)
        if (std::isfinite(value))
          v.push_back(value);
      if (v.size() < 2)
        return {nan, v.size()};
      const auto mc = mean_cv(v);
      return {mc.second * mc.first, v.size()};
    }

    /**
     * The study.csv of runs [@p first, @p end) (one series, sizes outer,
     * @p realizations seeds inner) in their series directory, and its
     * figures if @p plots; a size with a run unfinished is left out with
     * RunOptions::partial (an error otherwise). Returns the series' points
     * for the bounds of s.
     */
    SeriesResult
    collect_series(const std::vector<StudyRun> &runs,
                   const std::size_t            first,
                   const std::size_t            end,
                   const unsigned int           realizations,
                   const bool                   plots,
                   const RunOptions            &options)
    {
      SeriesResult result;
      result.seed.resize(realizations);
      const std::string  dir = runs[first].series_directory;
      std::ostringstream csv;
      csv << "b,realizations,sigma_p_mean,sigma_p_cv,delta_c_mean,delta_c_cv,"
             "delta_u_mean,delta_u_cv,delta_50_mean,delta_50_cv,s,s_ldem\n";
      for (std::size_t i = first; i < end; i += realizations)
      {
        // Each run's results, read once; a size with a run unfinished is
        // left out with --partial (and refused before this without it).
        std::vector<FinishedRunResults> results(realizations);
        std::size_t missing = results.size(); // the first run unfinished
        for (std::size_t j = results.size(); j-- > 0;)
          if (!read_finished_run(runs[i + j].prm.output_directory, results[j]))
            missing = j;
        if (missing < results.size())
        {
          if (!options.partial)
            throw std::runtime_error(runs[i + missing].prm.output_directory
                                     + "/summary.json has no results");
          if (!options.quiet)
            std::printf("study: %s%sb = %s m left out (not every run "
                        "finished)\n",
                        runs[i].variant.c_str(),
                        runs[i].variant.empty() ? "" : ", ",
                        short_number(runs[i].size).c_str());
          continue;
        }
        result.n_runs += realizations;
        std::vector<double> sigma_p, delta_c, delta_u, delta_50;
        for (const FinishedRunResults &r : results)
        {
          sigma_p.push_back(r.sigma_p);
          delta_c.push_back(r.delta_c);
          delta_u.push_back(r.delta_u);
          delta_50.push_back(r.delta_50);
        }
        const auto sp = mean_cv(sigma_p), dc = mean_cv(delta_c),
                   du = mean_cv(delta_u), d50 = mean_cv(delta_50);
        const double b = runs[i].size;
        const auto  &m = runs[i].prm.material;
        // R = the section's width: b for a prism, the neck for a dog-bone
        // (as each run's summary.json reports it).
        const double R = runs[i].prm.specimen.effective_neck_width();
        const postprocess::Brittleness brittle
          = postprocess::brittleness(sp.first,
                                     m.mean_fracture_energy,
                                     m.youngs_modulus,
                                     R,
                                     m.characteristic_length);
        result.mean.push_back({brittle.s, d50.first / dc.first});
        for (unsigned int r = 0; r < realizations; ++r)
          result.seed[r].push_back(
            {postprocess::brittleness(
               results[r].sigma_p, m.mean_fracture_energy, m.youngs_modulus, R)
               .s,
             results[r].delta_50 / results[r].delta_c});
        char row[512];
        std::snprintf(row,
                      sizeof(row),
                      "%.17g,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                      "%.17g,%.17g,%.17g\n",
                      b,
                      realizations,
                      sp.first,
                      sp.second,
                      dc.first,
                      dc.second,
                      du.first,
                      du.second,
                      d50.first,
                      d50.second,
                      brittle.s,
                      brittle.s_ldem);
        csv << row;
      }
      output::create_directory(dir);
      output::write_file_atomically(dir + "/study.csv", csv.str());
      if (plots)
        output::run_plot_script("plot_study.py", {dir}, options.quiet);
      return result;
    }

    /// The row of bounds.csv of the variant @p value: the bounds of s by
    /// the series' means, their standard deviation over the seeds' own
    /// bounds, and how many seeds' series cross each bound.
    std::string
    bounds_row(const std::string &value, const SeriesResult &series)
    {
      const postprocess::BrittlenessBounds by_means
        = postprocess::brittleness_bounds(series.mean);
      std::vector<double> ductile, brittle;
      for (const auto &points : series.seed)
      {
        const postprocess::BrittlenessBounds b
          = postprocess::brittleness_bounds(points);
        ductile.push_back(b.s_ductile);
        brittle.push_back(b.s_brittle);
      }
      const FiniteStatistics d = finite_statistics(ductile),
                             b = finite_statistics(brittle);
      // A value with a comma or a quote is quoted (RFC 4180).
      std::string cell = value;
      if (value.find_first_of(",\"") != std::string::npos)
      {
        cell = "\"";
        for (const char c : value)
          cell += c == '"' ? std::string("\"\"") : std::string(1, c);
        cell += "\"";
      }
      char row[256];
      std::snprintf(row,
                    sizeof(row),
                    ",%.17g,%.17g,%.17g,%.17g,%zu,%zu\n",
                    by_means.s_ductile,
                    d.sd,
                    by_means.s_brittle,
                    b.sd,
                    d.n,
                    b.n);
      return cell + row;
    }
  } // namespace

  void
  run_study(const Parameters &prm, const RunOptions &options)
  {
    const std::vector<StudyRun> runs = study_runs(prm);

    if (options.study_member > runs.size())
      throw InputError("--study-member " + std::to_string(options.study_member)
                       + ": the study has " + std::to_string(runs.size())
                       + " runs (" + std::to_string(prm.study.realizations)
                       + " realizations of each size, numbered from 1)");

    // Which runs had finished before (read by every rank before any group
    // starts, see the barrier below, so that all deal the same runs).
    std::vector<bool> finished_before(runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i)
    {
      FinishedRunResults ignored;
      finished_before[i]
        = read_finished_run(runs[i].prm.output_directory, ignored);
    }

    // Refuse before running anything if a finished run was made with another
    // model: its results must not be mixed in, nor overwritten. Entries that
    // only say where and how often files are written may differ
    // (model_identity()); a parameter added to the code since then counts
    // with its default.
    for (std::size_t i = 0; i < runs.size(); ++i)
    {
      if (!finished_before[i])
        continue;
      const StudyRun    &run = runs[i];
      const std::string &dir = run.prm.output_directory;
      Parameters         finished;
      try
      {
        finished = read_parameters(dir + "/parameters.prm", {});
      }
      catch (const InputError &e)
      {
        throw InputError(dir
                         + " holds a finished run whose parameters.prm this "
                           "version does not read ("
                         + e.what()
                         + "): remove it or choose another Output directory");
      }
      const std::string difference
        = parameter_difference(model_identity(finished),
                               model_identity(run.prm));
      if (!difference.empty())
        throw InputError(dir + " holds a finished run with other parameters ("
                         + difference
                         + "): remove it or choose another Output "
                           "directory");
    }

    const bool root = is_root_process();
    if (root && !options.collect_only)
    {
      output::create_directory(prm.output_directory);
      output::write_file_atomically(prm.output_directory + "/parameters.prm",
                                    parameters_text(prm));
    }

    // Under mpirun: the ranks form groups of RunOptions::ranks_per_run, and
    // the runs left to make are dealt to the groups in turn, each run on its
    // group's communicator (the same results on any number of ranks). One
    // run (--study-member) or a collection takes all the ranks.
    const unsigned int world = static_cast<unsigned int>(n_processes());
    const unsigned int per_run
      = (options.ranks_per_run == 0 || options.study_member > 0
         || options.collect_only)
          ? world
          : options.ranks_per_run;
    if (world % per_run != 0)
      throw InputError("--ranks-per-run " + std::to_string(per_run) + ": the "
                       + std::to_string(world)
                       + " ranks of mpirun do not form groups of "
                       + std::to_string(per_run));
    const unsigned int n_groups   = world / per_run;
    int                world_rank = 0;
    if (world > 1)
      MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
    const unsigned int group = static_cast<unsigned int>(world_rank) / per_run;
    MPI_Comm           group_comm = MPI_COMM_WORLD;
    if (n_groups > 1)
      MPI_Comm_split(MPI_COMM_WORLD,
                     static_cast<int>(group),
                     world_rank,
                     &group_comm);
    const bool group_root = world_rank % per_run == 0;
    if (world > 1)
      MPI_Barrier(MPI_COMM_WORLD);

    std::size_t n_done = 0, n_dealt = 0;
    for (const StudyRun &run : runs)
    {
      ++n_done;
      if (options.study_member > 0 && n_done != options.study_member)
        continue;
      const std::string dir      = run.prm.output_directory;
      const bool        finished = finished_before[n_done - 1];
      if (options.collect_only && !finished && !options.partial)
        throw InputError("--study-collect: " + dir + " (run "
                         + std::to_string(n_done)
                         + ") has not finished: run it first (the study, or "
                           "--study-member "
                         + std::to_string(n_done) + ")");
      if (options.collect_only)
        continue;
      // The group that makes this run (the first takes the finished ones,
      // to say so).
      const unsigned int dealt_to = finished ? 0 : n_dealt++ % n_groups;
      if (dealt_to != group)
        continue;
      const bool resume = !finished && has_checkpoint(dir);
      if (!options.quiet && group_root)
        std::printf("study: run %zu of %zu, b = %s m, seed %u: %s%s\n",
                    n_done,
                    runs.size(),
                    short_number(run.size).c_str(),
                    run.seed,
                    finished
                      ? "finished before, skipped"
                      : (resume ? "continued from its checkpoint" : "running"),
                    n_groups > 1 && !finished
                      ? (" (group " + std::to_string(group + 1) + " of "
                         + std::to_string(n_groups) + ")")
                          .c_str()
                      : "");
      std::fflush(stdout);
      if (finished)
        continue;
      RunOptions run_options   = options;
      run_options.restart      = resume;
      run_options.communicator = group_comm;
      // A group whose run fails stops every group: the others would wait for
      // it at the end for ever. (An interruption stops them all alike.)
      try
      {
        Simulator simulator(run.prm, run_options);
        simulator.run();
      }
      catch (const RunInterrupted &)
      {
        throw;
      }
      catch (const std::exception &e)
      {
        if (n_groups == 1)
          throw;
        if (group_root)
          std::cerr << "ldemfem: error in " << dir << ": " << one_line(e.what())
                    << std::endl;
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
      // Under MPI: the group's rank 0 has written summary.json before any
      // of its ranks reads it.
      if (per_run > 1)
        MPI_Barrier(group_comm);
    }
    // Every group's runs are written before rank 0 collects them.
    if (world > 1)
      MPI_Barrier(MPI_COMM_WORLD);
    if (n_groups > 1)
      MPI_Comm_free(&group_comm);
    if (!root || options.study_member > 0)
      return;

    std::size_t        n_collected = 0;
    std::ostringstream bounds;
    bounds << "variant,s_ductile,s_ductile_sd,s_brittle,s_brittle_sd,"
              "seeds_ductile,seeds_brittle\n";
    for (std::size_t first = 0; first < runs.size();)
    {
      std::size_t end = first;
      while (end < runs.size()
             && runs[end].series_directory == runs[first].series_directory)
        ++end;
      const SeriesResult series = collect_series(
        runs, first, end, prm.study.realizations, prm.output.plots, options);
      n_collected += series.n_runs;
      if (!prm.study.vary.empty())
        bounds << bounds_row(runs[first].variant, series);
      first = end;
    }
    if (!prm.study.vary.empty())
    {
      output::write_file_atomically(prm.output_directory + "/bounds.csv",
                                    bounds.str());
      if (prm.output.plots)
        output::run_plot_script("plot_bounds.py",
                                {prm.output_directory},
                                options.quiet);
    }
    if (!options.quiet)
      std::printf("study: %zu runs collected, %s/%s written\n",
                  n_collected,
                  prm.output_directory.c_str(),
                  prm.study.vary.empty() ? "study.csv"
                                         : "bounds.csv and each variant's "
                                           "study.csv");
  }
} // namespace ldemfem
