#ifndef ldemfem_core_study_h
#define ldemfem_core_study_h

#include <ldemfem/core/parameters.h>
#include <ldemfem/core/simulator.h>

#include <string>
#include <vector>

namespace ldemfem
{
  /// The first parameter whose value differs between the .prm texts @p a
  /// and @p b (both written by write_parameters()), as
  /// "Subsection/Name = A (now B)"; "" if they are equal.
  std::string parameter_difference(const std::string &a, const std::string &b);

  /// The numbers a finished run contributes to a study or a calibration
  /// (summary.json `results`; NaN where it holds no number).
  struct FinishedRunResults
  {
    /// `sigma_p` [Pa], `delta_c`, `delta_u`, `delta_50` [m].
    double sigma_p, delta_c, delta_u, delta_50;
  };

  /// Whether @p directory holds a finished run (a summary.json with a
  /// `results` object); if so, its numbers into @p results.
  bool read_finished_run(const std::string  &directory,
                         FinishedRunResults &results);

  /// Whether @p directory holds a checkpoint (checkpoint-*.h5) to continue
  /// an unfinished run from.
  bool has_checkpoint(const std::string &directory);

  /// Whether @p prm asks for a study (`Study/Sizes` not empty,
  /// `Study/Realizations` > 1 or `Study/Vary` set) rather than one specimen.
  bool is_study(const Parameters &prm);

  /// One run of a study: its parameters and where it writes.
  struct StudyRun
  {
    /// Size b [m] of the square specimen.
    double size;
    /// Random seed of this realization.
    unsigned int seed;
    /// The parameters of the run (`Output directory` included:
    /// `<series>/b<size>/seed<seed>`).
    Parameters prm;
    /// The value of `Study/Vary` this run takes ("" without `Vary`).
    std::string variant;
    /// Where its series (one variant's sizes x seeds) writes study.csv and
    /// its figures: the study's directory, or `<study dir>/<variant>` with
    /// `Vary` (variant_directory()).
    std::string series_directory;
  };

  /// The directory name of the variant @p value of `Study/Vary`: its
  /// letters, digits, '.', '+' and '-' kept, every other run of characters
  /// one '_' ("lower" -> "lower", "2e9 Pa" -> "2e9_Pa").
  std::string variant_directory(const std::string &value);

  /**
   * The runs of the study @p prm, variants outer, then sizes, then seeds:
   * for every value of `Study/Values` (@p prm with `Study/Vary` set to it;
   * one variant, @p prm, without `Vary`) and every b of `Study/Sizes` (or,
   * if empty, the Width and Height of `subsection Specimen`), a specimen b
   * wide and `Study/Slenderness` x b high, of thickness `Study/Thickness`
   * (0: one module), seeds `Random seed`, `Random seed + 1`, ... up to
   * `Study/Realizations`. A value that cannot be set, or a variant whose
   * parameters do not check, is an InputError naming it.
   */
  std::vector<StudyRun> study_runs(const Parameters &prm);

  /**
   * Run the study @p prm: every run of study_runs() in its own directory,
   * then `study.csv` (one row per size: b, mean and CV of sigma_p, delta_c,
   * delta_u and delta_50, then s from the mean sigma_p and s_ldem: the
   * columns of Table 7 of the paper) and the study's figures
   * (scripts/plot_study.py).
   *
   * Resumes: a run whose directory holds a summary.json with `results` is
   * not repeated (but its parameters.prm must give the model_identity() of
   * the study's run, or this is an InputError); an unfinished run that left
   * a checkpoint continues from it; any other run starts afresh. With
   * RunOptions::study_member = K only the K-th run is made and no study.csv is
   * written.
   */
  void run_study(const Parameters &prm, const RunOptions &options);

  /// The dry run of every size of the study @p prm (its first seed: the
  /// model does not depend on the seed), each into its run directory.
  void dry_run_study(const Parameters &prm, const RunOptions &options);
} // namespace ldemfem

#endif
