#ifndef ldemfem_core_simulator_h
#define ldemfem_core_simulator_h

#include <ldemfem/core/parameters.h>

#include <mpi.h>

#include <memory>
#include <stdexcept>

namespace ldemfem
{
  /// How a run talks to the user (command-line options, not parameters).
  struct RunOptions
  {
    /// `--quiet`: print nothing but errors.
    bool quiet = false;
    /// Continue from the newest checkpoint in `Output directory` (whose
    /// parameters.prm the parameters came from) instead of starting afresh.
    bool restart = false;
    /// `--study-member K`: run only the K-th run of a study (1-based, sizes
    /// outer and seeds inner, as run_study() numbers them) and write no
    /// study.csv; 0: every run. For running a study's runs side by side.
    std::size_t study_member = 0;
    /// `--study-collect DIR`: run nothing; write a study's study.csv and
    /// figures from its finished runs (an InputError if one is not).
    bool collect_only = false;
    /// `--partial` (with `--study-collect`): leave out the sizes whose runs
    /// have not all finished instead of refusing.
    bool partial = false;
    /// `--ranks-per-run R`: under mpirun, a study runs its runs P / R at a
    /// time, each on a group of R ranks (run_study()); 0: every run on all
    /// the ranks. A single run always takes all of them.
    unsigned int ranks_per_run = 1;
    /// The ranks that share one run: MPI_COMM_WORLD, or a study group's
    /// own communicator (run_study() sets it).
    MPI_Comm communicator = MPI_COMM_WORLD;
    /// The MPI processes on this machine (of MPI_COMM_WORLD, counted once
    /// at start-up by processes_on_this_machine()), which share its memory.
    unsigned int ranks_on_machine = 1;
  };

  /**
   * A run stopped alike on every MPI rank (a signal asked it to stop after
   * its checkpoint): an error, but no rank is left waiting for the others.
   */
  class RunInterrupted : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// Whether this process is rank 0 of MPI_COMM_WORLD (true without MPI):
  /// the one that writes the files and prints.
  bool is_root_process();

  /// The number of processes of MPI_COMM_WORLD (1 without MPI).
  int n_processes();

  /// The processes of MPI_COMM_WORLD on this machine (1 without MPI).
  /// Collective on MPI_COMM_WORLD.
  unsigned int processes_on_this_machine();

  /**
   * One specimen: builds the model from the parameters, steps it to the end
   * of the loading and writes the output files of doc/outputs.md into
   * `Output directory`. Under mpirun every rank constructs and runs it: the
   * ranks share the lattice (the same results bit for bit on any number of
   * ranks) and rank 0 writes the files.
   */
  class Simulator
  {
  public:
    /// Build nothing yet; @p prm has been checked by read_parameters().
    Simulator(const Parameters &prm, const RunOptions &options);
    ~Simulator();

    /// Build the model, write parameters.prm and summary.json (model size and
    /// time step only) and return without stepping.
    void dry_run();

    /// Build the model and run it: the stages of the explicit loop until the
    /// final displacement or complete failure, then the summary.
    void run();

  private:
    class Impl;
    std::unique_ptr<Impl> impl;
  };
} // namespace ldemfem

#endif
