#ifndef ldemfem_core_simulator_h
#define ldemfem_core_simulator_h

#include <ldemfem/core/parameters.h>

#include <memory>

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
  };

  /**
   * One specimen: builds the model from the parameters, steps it to the end
   * of the loading and writes the output files of INTERFACE.md into
   * `Output directory`.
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
