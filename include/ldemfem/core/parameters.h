#ifndef ldemfem_core_parameters_h
#define ldemfem_core_parameters_h

#include <ldemfem/core/coupling_parameters.h>
#include <ldemfem/core/loading_parameters.h>
#include <ldemfem/core/run_parameters.h>
#include <ldemfem/core/specimen_parameters.h>

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

/**
 * @file
 * The run's parameters as plain structs, one per subsection of the parameter
 * file (doc/interface.md), in the headers of their groups
 * (core/specimen_parameters.h, core/loading_parameters.h,
 * core/coupling_parameters.h, core/run_parameters.h), each declaring and
 * checking its own entries. Only source/core/ touches deal.II's
 * ParameterHandler (core/parameter_entries.h); everything else receives
 * these structs by const&. SI units throughout.
 */

namespace ldemfem
{
  /// All parameters of a run.
  struct Parameters
  {
    /// `Output directory`.
    std::string output_directory = "ldemfem-output";
    /// `Random seed`.
    unsigned int random_seed = 1;

    MaterialParameters        material;
    LatticeParameters         lattice;
    SpecimenParameters        specimen;
    LoadingParameters         loading;
    GripParameters            grips;
    TimeIntegrationParameters time_integration;
    CouplingParameters        coupling;
    StudyParameters           study;
    OutputParameters          output;

    /// Declare every entry of the parameter file (doc/interface.md), the
    /// top level's and each subsection's in their order, bound to these
    /// fields (their values now are the defaults).
    void declare(ParameterDeclarer &d);

    /// Check every value and combination, the top level's and each
    /// subsection's in their order; throws ParameterError (an InputError)
    /// naming the entry at fault as @p c knows it.
    void check(const ParameterChecks &c) const;
  };

  /// An error in the user's input: the message names the parameter (and the
  /// file) at fault.
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /// @p message with every run of white space made one blank and the ends
  /// trimmed: how errors reach the user (one line).
  std::string one_line(const std::string &message);

  /**
   * Read the parameters: the defaults, then @p file (if not empty), then each
   * "Subsection/Name=value" of @p overrides in order. Checks every value and
   * their combinations; throws InputError with one message otherwise.
   */
  Parameters read_parameters(const std::string              &file,
                             const std::vector<std::string> &overrides);

  /**
   * Read the parameters from @p text in .prm form (a parameters.prm that a
   * run wrote, kept in its checkpoint): the defaults, then @p text, then
   * the "Subsection/Name=value" of @p overrides. Checks them as
   * read_parameters() does; an error names @p name as the file.
   */
  Parameters read_parameters_text(const std::string              &text,
                                  const std::string              &name,
                                  const std::vector<std::string> &overrides
                                  = {});

  /// Write every parameter with its default, pattern and documentation in
  /// .prm form (a valid input file).
  void print_parameters(std::ostream &out);

  /// Write @p prm, every value included, in .prm form.
  void write_parameters(const Parameters &prm, std::ostream &out);

  /**
   * The parameters that define a run's results, in .prm form without
   * documentation or defaults (values only, so that a version that words a
   * parameter's documentation or sets its default otherwise gives the same
   * identity to the same model): @p prm with
   * `Output directory`, `subsection Study` and every `Output` entry but
   * `Curve interval` set to their defaults (they change where and how often
   * files are written, not a number of the model). Two runs with the same
   * identity give the same results; a checkpoint, or a finished run of a
   * study, is reused only under its own identity (compare them with
   * parameter_difference()).
   */
  std::string model_identity(const Parameters &prm);

  /// Check the values and combinations of @p prm; throw InputError naming
  /// the parameter at fault.
  void check_parameters(const Parameters &prm);
} // namespace ldemfem

#endif
