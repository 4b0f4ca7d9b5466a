/**
 * @file
 * The `ldemfem` command (doc/interface.md §1, "Commands"): parse the command
 * line, read the parameters, hand them to the Simulator. Nothing else lives
 * here.
 *
 *   ldemfem [FILE.prm] [--set "Subsection/Name=value"]... [--dry-run]
 *           [--quiet] [--restart DIR] [--study-member K]
 *           [--ranks-per-run R]
 *   ldemfem --study-collect DIR [--partial]
 *   ldemfem --print-parameters
 *   ldemfem brittleness --sigma-p PA --fracture-energy N_PER_M
 *           --youngs-modulus PA --size M [--d-eq M]
 *   ldemfem calibrate [FILE.prm] [--set ...]... --sigma-p PA [--seeds N]
 *           [--tolerance T] [--max-iterations N] [--d-eq-start M] [--quiet]
 *
 * Exit status: 0 on success, 1 for bad input or a failed run (one line
 * "ldemfem: error: ..." on standard error), 2 for a malformed command line.
 */

#include <ldemfem/core/calibration.h>
#include <ldemfem/core/parameters.h>
#include <ldemfem/core/simulator.h>
#include <ldemfem/core/study.h>
#include <ldemfem/postprocess/brittleness.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <CLI/CLI.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  /// What the command line asks for.
  struct CommandLine
  {
    std::string              file;
    std::vector<std::string> overrides;
    std::string              restart_directory;
    std::size_t              study_member = 0;
    /// `--ranks-per-run R` (RunOptions::ranks_per_run); given: whether it
    /// was on the command line.
    unsigned int ranks_per_run       = 1;
    bool         ranks_per_run_given = false;
    std::string  collect_directory;
    bool         partial          = false;
    bool         print_parameters = false;
    bool         dry_run          = false;
    bool         quiet            = false;

    /// Arguments of `ldemfem brittleness`.
    double sigma_p         = 0.0;
    double fracture_energy = 0.0;
    double youngs_modulus  = 0.0;
    double size            = 0.0;
    double d_eq            = 0.0;

    /// Arguments of `ldemfem calibrate` (its --sigma-p is sigma_p above).
    ldemfem::CalibrationOptions calibration;
  };

  /// `ldemfem brittleness`: the numbers of paper Eqs. 1, 2, 14.
  void
  print_brittleness(const CommandLine &cl)
  {
    const ldemfem::postprocess::Brittleness b
      = ldemfem::postprocess::brittleness(
        cl.sigma_p, cl.fracture_energy, cl.youngs_modulus, cl.size, cl.d_eq);
    std::printf("s %.6g\n", b.s);
    std::printf("s_E %.6g\n", b.s_E);
    if (cl.d_eq > 0.0)
      std::printf("s_LDEM %.6g\n", b.s_ldem);
    std::printf("K_c %.6g\n", b.K_c);
    std::printf("class %s\n",
                ldemfem::postprocess::to_string(b.class_by_s).c_str());
  }

  /// `ldemfem calibrate`: d_eq from one test (doc/model.md §6c).
  void
  run_calibration(const CommandLine &cl, const bool root)
  {
    ldemfem::RunOptions options;
    options.quiet                    = cl.quiet || !root;
    ldemfem::CalibrationOptions opts = cl.calibration;
    opts.sigma_p                     = cl.sigma_p;
    ldemfem::calibrate(ldemfem::read_parameters(cl.file, cl.overrides),
                       opts,
                       options);
  }

  /// The parameters from the file and the overrides (or, with --restart
  /// DIR, from DIR/parameters.prm); then one run or a study.
  void
  run(const CommandLine &cl, const bool root)
  {
    if (cl.print_parameters)
    {
      // Without a file or overrides: the defaults, with documentation and
      // patterns. With them: the values they give, in the same form.
      if (cl.file.empty() && cl.overrides.empty())
      {
        if (root)
          ldemfem::print_parameters(std::cout);
      }
      else
      {
        const ldemfem::Parameters prm
          = ldemfem::read_parameters(cl.file, cl.overrides);
        if (root)
          ldemfem::write_parameters(prm, std::cout);
      }
      return;
    }

    ldemfem::RunOptions options;
    options.quiet            = cl.quiet || !root;
    options.study_member     = cl.study_member;
    options.ranks_per_run    = cl.ranks_per_run;
    options.ranks_on_machine = ldemfem::processes_on_this_machine();

    // --restart DIR and --study-collect DIR read DIR/parameters.prm, the
    // parameters the run or study was made with; overrides may change what
    // does not define the model (e.g. Output entries).
    const bool        collect = !cl.collect_directory.empty();
    const std::string flag    = collect ? "--study-collect" : "--restart";
    const std::string dir
      = collect ? cl.collect_directory : cl.restart_directory;
    if (collect && !cl.restart_directory.empty())
      throw ldemfem::InputError("--restart and --study-collect: give one");
    ldemfem::Parameters prm;
    if (dir.empty())
      prm = ldemfem::read_parameters(cl.file, cl.overrides);
    else
    {
      if (!cl.file.empty())
        throw ldemfem::InputError(flag + " \"" + dir + "\" and the file \""
                                  + cl.file + "\": " + flag
                                  + " reads DIR/parameters.prm; give one or "
                                    "the other");
      if (cl.dry_run)
        throw ldemfem::InputError(flag + " and --dry-run: nothing to "
                                  + (collect ? "collect" : "continue")
                                  + " in a dry run");
      if (!std::filesystem::is_regular_file(dir + "/parameters.prm"))
        throw ldemfem::InputError(flag + " \"" + dir
                                  + "\": no parameters.prm there (not an "
                                    "ldemfem output directory)");
      prm = ldemfem::read_parameters(dir + "/parameters.prm", cl.overrides);
      prm.output_directory = dir;
      options.restart      = !ldemfem::is_study(prm);
      if (collect && !ldemfem::is_study(prm))
        throw ldemfem::InputError("--study-collect \"" + dir
                                  + "\": it holds one run, not a study");
      options.collect_only = collect;
    }
    if (cl.partial && !collect)
      throw ldemfem::InputError("--partial needs --study-collect DIR");
    options.partial = cl.partial;
    if (cl.study_member > 0
        && (!ldemfem::is_study(prm) || cl.dry_run || collect))
      throw ldemfem::InputError(
        "--study-member " + std::to_string(cl.study_member)
        + (cl.dry_run ? " and --dry-run: a dry run builds every size"
           : collect  ? " and --study-collect: give one"
                      : ": the parameters ask for one run, not a study "
                        "(Study/Sizes empty and Study/Realizations = 1)"));
    if (cl.ranks_per_run_given
        && (!ldemfem::is_study(prm) || cl.dry_run || collect
            || cl.study_member > 0))
      throw ldemfem::InputError(
        "--ranks-per-run " + std::to_string(cl.ranks_per_run)
        + ": only a study's runs are shared out among groups of ranks (one "
          "run, a dry run, --study-member and --study-collect take all the "
          "ranks)");
    if (ldemfem::is_study(prm))
    {
      // Each group's rank 0 prints its own runs.
      if (options.ranks_per_run > 0 && !cl.dry_run && !collect
          && cl.study_member == 0)
        options.quiet = cl.quiet;
      if (cl.dry_run)
        ldemfem::dry_run_study(prm, options);
      else
        ldemfem::run_study(prm, options);
      return;
    }
    ldemfem::Simulator simulator(prm, options);
    if (cl.dry_run)
      simulator.dry_run();
    else
      simulator.run();
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool                               root
    = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  CommandLine cl;
  CLI::App    app{"ldemfem: Lattice Discrete Element Method for the fracture "
                  "of quasi-brittle materials, coupled with deal.II finite "
                  "elements."};
  app.add_option("file",
                 cl.file,
                 "Parameter file (.prm, or .json); none: the embedded "
                 "default case");
  app
    .add_option("--set",
                cl.overrides,
                "Override one parameter after the file is read, as "
                "\"Subsection/Name=value\"; repeatable")
    ->type_name("SUB/NAME=VALUE")
    ->allow_extra_args(false);
  app.add_flag("--print-parameters",
               cl.print_parameters,
               "Write every parameter with its default, pattern and "
               "documentation (.prm form) to standard output and exit");
  app.add_flag("--dry-run",
               cl.dry_run,
               "Build the model, write summary.json and exit without "
               "stepping");
  app.add_option("--restart",
                 cl.restart_directory,
                 "Continue a run from the newest checkpoint in DIR");
  app.add_flag("--quiet,-q", cl.quiet, "Print nothing but errors");
  app
    .add_option("--study-member",
                cl.study_member,
                "Make only the K-th run of the study (from 1, sizes outer, "
                "seeds inner) and write no study.csv: for running a study's "
                "runs side by side; then the study without it collects them")
    ->type_name("K")
    ->check(CLI::PositiveNumber);
  app
    .add_option("--study-collect",
                cl.collect_directory,
                "Write study.csv and the figures of the study in DIR from its "
                "finished runs (--study-member), running nothing; an error if "
                "a run is not finished")
    ->type_name("DIR");
  app
    .add_option("--ranks-per-run",
                cl.ranks_per_run,
                "Under mpirun -np P, a study makes P / R of its runs at a "
                "time, each on R ranks (0: every run on all P ranks, one "
                "after the other)")
    ->type_name("R")
    ->capture_default_str()
    ->check(CLI::NonNegativeNumber)
    ->each([&cl](const std::string &) { cl.ranks_per_run_given = true; });
  app.add_flag("--partial",
               cl.partial,
               "With --study-collect: leave out the sizes whose runs have "
               "not all finished (named on standard output) instead of "
               "refusing");

  // A finite number > 0; CLI::PositiveNumber prints DBL_MAX in full.
  const CLI::Validator positive(
    [](std::string &text) -> std::string
    {
      double value = 0.0;
      if (!CLI::detail::lexical_cast(text, value) || !(value > 0.0)
          || !std::isfinite(value))
        return "must be a positive number, not \"" + text + "\"";
      return "";
    },
    "> 0");

  CLI::App *brittleness = app.add_subcommand(
    "brittleness",
    "Print the brittleness numbers s, s_E, s_LDEM (with --d-eq), K_c and the "
    "class by s, one \"name value\" per line");
  brittleness->add_option("--sigma-p", cl.sigma_p, "Peak stress sigma_p [Pa]")
    ->required()
    ->check(positive);
  brittleness->add_option("--fracture-energy", cl.fracture_energy, "G_f [N/m]")
    ->required()
    ->check(positive);
  brittleness->add_option("--youngs-modulus", cl.youngs_modulus, "E [Pa]")
    ->required()
    ->check(positive);
  brittleness->add_option("--size", cl.size, "Structural size R [m]")
    ->required()
    ->check(positive);
  brittleness->add_option("--d-eq", cl.d_eq, "Characteristic length d_eq [m]")
    ->check(positive);

  CLI::App *calibrate = app.add_subcommand(
    "calibrate",
    "Calibrate d_eq on one test (doc/model.md section 6c): simulate the "
    "specimen of FILE and --set, correct d_eq, repeat until the simulated "
    "sigma_p matches --sigma-p; writes calibration.json and calibration.csv "
    "into the Output directory");
  calibrate->add_option("file", cl.file, "Parameter file of the specimen");
  calibrate
    ->add_option("--set", cl.overrides, "Override one parameter, as for a run")
    ->type_name("SUB/NAME=VALUE")
    ->allow_extra_args(false);
  calibrate->add_flag("--quiet,-q", cl.quiet, "Print nothing but errors");
  calibrate
    ->add_option("--sigma-p", cl.sigma_p, "The test's peak stress sigma_p [Pa]")
    ->required()
    ->check(positive);
  calibrate
    ->add_option("--seeds",
                 cl.calibration.seeds,
                 "Realizations per iteration (seeds Random seed, +1, ...)")
    ->capture_default_str()
    ->check(CLI::PositiveNumber);
  calibrate
    ->add_option("--tolerance",
                 cl.calibration.tolerance,
                 "Converged when the mean simulated sigma_p is within this "
                 "fraction of the test's")
    ->capture_default_str()
    ->check(CLI::Range(0.0, 0.5));
  calibrate
    ->add_option("--max-iterations",
                 cl.calibration.max_iterations,
                 "Iterations at most")
    ->capture_default_str()
    ->check(CLI::PositiveNumber);
  calibrate
    ->add_option("--d-eq-start",
                 cl.calibration.start,
                 "d_eq of the first iteration [m] (default: the paper's step "
                 "2, s^2 R)")
    ->check(positive);

  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::CallForHelp &e)
  {
    return root ? app.exit(e) : 0;
  }
  catch (const CLI::CallForAllHelp &e)
  {
    return root ? app.exit(e) : 0;
  }
  catch (const CLI::ParseError &e)
  {
    if (root)
      std::cerr << "ldemfem: error: " << e.what() << " (see ldemfem --help)"
                << std::endl;
    return 2;
  }

  try
  {
    if (brittleness->parsed())
    {
      if (root)
        print_brittleness(cl);
    }
    else if (calibrate->parsed())
      run_calibration(cl, root);
    else
      run(cl, root);
  }
  catch (const dealii::ExceptionBase &e)
  {
    // deal.II's own message, without its banner.
    std::ostringstream info;
    e.print_info(info);
    if (root)
      std::cerr << "ldemfem: error: " << ldemfem::one_line(info.str())
                << std::endl;
    return 1;
  }
  catch (const std::exception &e)
  {
    // InputError and every other failure: one line, once. Input errors and
    // interruptions happen on every MPI rank alike; any other failure may
    // be one rank's alone (e.g. rank 0 cannot write a file), and the others
    // would wait for it for ever: stop them all.
    const bool alike
      = dynamic_cast<const ldemfem::InputError *>(&e) != nullptr
        || dynamic_cast<const ldemfem::RunInterrupted *>(&e) != nullptr;
    const unsigned int n_ranks
      = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    if (root || (!alike && n_ranks > 1))
      std::cerr << "ldemfem: error"
                << (root ? std::string()
                         : " on rank "
                             + std::to_string(
                               dealii::Utilities::MPI::this_mpi_process(
                                 MPI_COMM_WORLD)))
                << ": "
                << (dynamic_cast<const std::bad_alloc *>(&e) != nullptr
                      // What the memory check (core/memory_estimate.h) did
                      // not foresee: a part it does not count (a hybrid's
                      // far field), or memory taken meanwhile.
                      ? std::string("out of memory (the model, or a part of "
                                    "it that the memory estimate does not "
                                    "count, did not fit)")
                      : ldemfem::one_line(e.what()))
                << std::endl;
    if (!alike && n_ranks > 1)
      MPI_Abort(MPI_COMM_WORLD, 1);
    return 1;
  }
  return 0;
}
