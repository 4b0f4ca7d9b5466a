#ifndef ldemfem_core_run_checkpoint_h
#define ldemfem_core_run_checkpoint_h

#include <ldemfem/core/parameters.h>
#include <ldemfem/output/files.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace ldemfem
{
  namespace loading
  {
    class QuasiStaticControl;
  }
  namespace model
  {
    class Model;
  }

  /**
   * The state of the loading loop besides the model's: what a checkpoint
   * holds for the simulator (its entries `step`, `loop`, `curve`,
   * `field_times` and `last_field_step`, doc/outputs.md).
   */
  struct LoopState
  {
    /// Steps taken.
    std::size_t step = 0;
    /// The largest stress so far [Pa].
    double peak = 0.0;
    /// The grip's displacement where #peak was reached [m].
    double peak_displacement = 0.0;
    /// Rotations of the lower and upper platens at the peak [rad]
    /// (Grips/Type = rotating).
    std::array<double, 2> peak_rotation{{0.0, 0.0}};
    /// A hybrid's far-field strain (model::Model::far_field_strain()) at
    /// the last curve row that set the peak [-].
    double far_field_strain_at_peak = 0.0;
    /// Every row of curve.csv so far.
    std::vector<output::CurveRow> curve;
    /// The grip's displacement at which the next field output is due [m].
    double next_field = 0.0;
    /// The step of the last field output.
    std::size_t last_field_step = 0;
    /// The time of every entry of fields.pvd so far [s].
    std::vector<double> field_times;
  };

  /**
   * Checkpoints of a run, `checkpoint-NNNNNNNNNN.h5` in `Output directory`
   * (output/checkpoint.h stores them; the entries are those of
   * doc/outputs.md, "Checkpoints and restart"): when one is due, writing
   * one of the model, the loop and the grip's controller, and restoring
   * them from the newest. Under MPI every rank calls write() and restore();
   * rank 0 writes the file.
   */
  class RunCheckpoint
  {
  public:
    /**
     * The checkpoints of the run of @p prm on @p model, with the grip's
     * controller @p grip_control (`Loading/Control = quasi-static`; null
     * otherwise). All three must outlive this object.
     */
    RunCheckpoint(const Parameters                  &prm,
                  model::Model                      &model,
                  loading::QuasiStaticControl *const grip_control);

    /// Count the wall interval from now (the loop starts).
    void start_clock();

    /// Whether a checkpoint is due after step @p step: every
    /// `Output/Checkpoint interval` steps or `Checkpoint wall interval`
    /// minutes since the last one.
    bool due(const std::size_t step) const;

    /**
     * Write the checkpoint of @p loop and of the model now: the model's
     * arrays from where they are, without a copy, and the two newest kept.
     * Collective.
     */
    void write(const LoopState &loop);

    /**
     * Continue from the newest checkpoint of `Output directory`: refuse it
     * (InputError naming the file, and the previous one to fall back to)
     * if it is corrupt or truncated, or was made with other parameters;
     * otherwise restore the model, the grip's controller and @p loop.
     * Returns the path of the checkpoint. Collective.
     */
    std::string restore(LoopState &loop);

    /// Checkpoints written by this object.
    std::size_t
    n_written() const
    {
      return written;
    }

  private:
    using Clock = std::chrono::steady_clock;

    const Parameters            &prm;
    model::Model                &model;
    loading::QuasiStaticControl *grip_control;
    Clock::time_point            last_time;
    std::size_t                  written = 0;
  };
} // namespace ldemfem

#endif
