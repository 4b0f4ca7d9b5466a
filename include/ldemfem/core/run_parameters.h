#ifndef ldemfem_core_run_parameters_h
#define ldemfem_core_run_parameters_h

#include <string>
#include <vector>

/**
 * @file
 * The parameters of what is run and written: `subsection Study` and
 * `subsection Output` (doc/interface.md §2).
 * Declared and checked side by side in source/core/run_parameters.cc; SI
 * units throughout.
 */

namespace ldemfem
{
  class ParameterDeclarer;
  class ParameterChecks;
  struct Parameters;

  /// `subsection Study`.
  struct StudyParameters
  {
    /// `Sizes` b [m]: each makes a square b x b specimen; empty: the single
    /// specimen of `subsection Specimen`.
    std::vector<double> sizes;
    /// `Realizations`: seeds `Random seed`, `Random seed + 1`, ...
    unsigned int realizations = 1;
    /// `Thickness` [m] of every specimen of the study; 0: one module
    /// (`Lattice/Module size`).
    double thickness = 0.0;
    /// `Slenderness` H / b [-]: each specimen of `Sizes` is b wide and
    /// Slenderness x b high.
    double slenderness = 1.0;
    /// `Vary`: the entry ("Subsection/Name") that takes each of `Values` in
    /// turn, each value a variant with the whole series of its own
    /// (run_study()); empty: one series.
    std::string vary;
    /// `Values` of `Vary`, separated by ';' (so that a value may hold
    /// commas).
    std::string values;

    /// The values of `Values`, each trimmed; empty entries left out.
    std::vector<std::string> value_list() const;

    /// Declare the entries of this subsection, bound to these fields (their
    /// values now are the defaults).
    void declare(ParameterDeclarer &d);

    /// Check these values, alone and with the rest of @p prm (of which this
    /// is a part), naming each entry as @p c knows it.
    void check(const Parameters &prm, const ParameterChecks &c) const;
  };

  /// `subsection Output`.
  struct OutputParameters
  {
    /// `Curve interval`: steps between rows of curve.csv; 0: automatic
    /// (about 2000 rows up to the peak).
    unsigned int curve_interval = 0;
    /// `Progress interval` [s] of wall time between progress reports.
    double progress_interval = 2.0;
    /// `Field interval` [m]: displacement of the pulled grip between field
    /// outputs (VTU files of the lattice, listed in fields.pvd); the final
    /// state is always written. 0: automatic, a tenth of the expected
    /// displacement at failure (Simulator::expected_final_displacement()).
    double field_interval = 0.0;
    /// `Checkpoint interval` [steps] between checkpoints; 0: none by steps.
    unsigned int checkpoint_interval = 0;
    /// `Checkpoint wall interval` [min] of wall time between checkpoints; 0:
    /// none by time.
    double checkpoint_wall_interval = 30.0;
    /// `Plots`: draw curve.png and damage.png (study: its figures) with
    /// scripts/plot_run.py and scripts/plot_study.py after the run.
    bool plots = true;
    /// `Timing`: write timing.csv, one row per row of curve.csv: the step,
    /// the wall time of the step loop so far [s] and the bar counts, from
    /// which the rate of each stretch of the run follows
    /// (benchmarks/failure_runs.py).
    bool timing = false;

    /// Declare the entries of this subsection, bound to these fields (their
    /// values now are the defaults).
    void declare(ParameterDeclarer &d);

    /// Check these values, alone and with the rest of @p prm (of which this
    /// is a part), naming each entry as @p c knows it.
    void check(const Parameters &prm, const ParameterChecks &c) const;
  };
} // namespace ldemfem

#endif
