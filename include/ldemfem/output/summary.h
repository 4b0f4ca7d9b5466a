#ifndef ldemfem_output_summary_h
#define ldemfem_output_summary_h

#include <ldemfem/postprocess/brittleness.h>
#include <ldemfem/postprocess/curve_characteristics.h>
#include <ldemfem/random/weibull_field.h>
#include <ldemfem/time_integration/model_state.h>

#include <array>
#include <cstddef>
#include <optional>
#include <string>

/**
 * @file
 * What a run reports when it ends (or, a dry run, once its model is built):
 * summary.json (doc/outputs.md, doc/interface.md §3) and the lines printed
 * on standard output.
 */

namespace ldemfem
{
  namespace loading
  {
    class QuasiStaticControl;
  }

  namespace output
  {
    /// The size of a run's model (summary.json's `model`).
    struct ModelSize
    {
      /// Lattice modules in x, y and z (of the band, in a hybrid run).
      std::array<unsigned int, 3> modules{{0, 0, 0}};
      /// `Lattice/Module size` [m].
      double module_size = 0.0;
      /// Lattice nodes and bars, platen nodes and links excluded.
      std::size_t nodes = 0, bars = 0;
      /// Platen nodes and the platen links to them.
      std::size_t platen_nodes = 0, platen_links = 0;
      /// A hybrid's FE cells and DOFs and the lattice nodes tied to them.
      std::size_t fe_cells = 0, fe_dofs = 0, bridged_nodes = 0;
      /// Memory of the lattice's arrays, and of the process after the set-up
      /// [bytes].
      std::size_t lattice_bytes = 0, resident_bytes_after_setup = 0;
      /// What the process was estimated to hold after the set-up, before
      /// the model was built (resident then + MemoryEstimate::model_bytes)
      /// [bytes].
      std::size_t estimated_bytes_after_setup = 0;
      /// MPI ranks and threads per rank.
      unsigned int mpi_ranks = 1, threads_per_rank = 1;
    };

    /// `Coupling/Enabled = true`: the band and overlap the run took
    /// (choose_coupling_band()), summary.json's `model.coupling`.
    struct CouplingReport
    {
      /// false: the whole specimen is lattice.
      bool hybrid = true;
      /// Whether the band and the overlap were chosen for the size.
      bool automatic_band = false, automatic_overlap = false;
      /// Heights of the specimen and the band, the overlap's width
      /// [modules].
      long height_modules = 0, band_modules = 0, overlap_modules = 0;
      /// The band's height and the overlap's width [m].
      double lattice_height = 0.0, overlap_width = 0.0;
      /// `Coupling/Far field law`.
      std::string far_field_law;
      /// Why this band, one sentence.
      std::string reason;
    };

    /// A hybrid's far field against the strain at which the lattice would
    /// do what the far field cannot (doc/hybrid.md section 11), summary.json's
    /// `results.far_field_strain`.
    struct FarFieldStrainReport
    {
      /// The far field's largest principal strain, outside the overlaps, at
      /// the last curve row that set the peak [-].
      double at_peak = 0.0;
      /// The strain it is compared with [-], and what that is
      /// (`first_damage`: the bars' mean eps_p, elastic far field;
      /// `calibrated_peak`: the last strain of the damage law's curve).
      double      reference = 0.0;
      std::string reference_kind;
      /// The warning's fraction of #reference [-], and whether #at_peak
      /// passed it.
      double fraction = 0.0;
      bool   warning  = false;
    };

    /// The grip's controller of `Loading/Control = quasi-static` as the run
    /// left it.
    struct GripHoldsReport
    {
      /// The controller (its state and settings).
      const loading::QuasiStaticControl *control = nullptr;
      /// Steps between its checks.
      std::size_t check_interval_steps = 0;
    };

    /**
     * Everything a run reports. The members up to #setup_seconds are known
     * once the model is built (a dry run reports those only); the rest once
     * it has run (#stepped).
     */
    struct RunReport
    {
      /// The model's size.
      ModelSize model;
      /// Time step [s] and damping coefficient [1/s].
      double time_step = 0.0, damping = 0.0;
      /// The grip's rate [m/s] and ramp time [s].
      double displacement_rate = 0.0, ramp_time = 0.0;
      /// `Loading/Control`, as in the parameter file.
      std::string loading_control;
      /// Mean and CV of the bars' fracture energies.
      random::SampleStatistics fracture_energy_realised{0.0, 0.0};
      /// Wall time of the set-up [s].
      double setup_seconds = 0.0;
      /// `Coupling/Enabled = true`: the band it took.
      std::optional<CouplingReport> coupling;

      /// Whether the loop ran (false: a dry run).
      bool stepped = false;
      /// Steps taken (from the start, a restart's included).
      std::size_t steps = 0;
      /// Steps of this process's loop (since the restart, if any).
      std::size_t loop_steps = 0;
      /// Wall time of the step loop, of the whole run and of MPI
      /// communication [s].
      double loop_seconds = 0.0, wall_seconds = 0.0, mpi_seconds = 0.0;
      /// A hybrid's step time by part (lattice, far fields, coupling) [s].
      std::optional<std::array<double, 3>> hybrid_step_seconds;
      /// The grip's displacement at the end [m].
      double final_displacement = 0.0;
      /// Whether the run ended by complete failure (not at the final
      /// displacement).
      bool failed = false;
      /// The curve's values and the brittleness numbers.
      postprocess::CurveCharacteristics curve;
      /// Brittleness numbers and the class by s.
      postprocess::Brittleness brittleness{};
      /// Bars by state at the end.
      time_integration::BarCounts bars;
      /// The energies of the last row of curve.csv [J].
      time_integration::Energies energies;
      /// The largest K/U from a quarter of the peak stress to the peak.
      double max_kinetic_over_elastic_before_peak = 0.0;
      /// Rotations of the lower and upper platens at the peak [rad]
      /// (Grips/Type = rotating).
      std::optional<std::array<double, 2>> platen_rotation_at_peak;
      /// A hybrid's far field at the peak against its reference strain.
      std::optional<FarFieldStrainReport> far_field_strain;
      /// The grip's holds (Loading/Control = quasi-static).
      std::optional<GripHoldsReport> grip_holds;
      /// Checkpoints written, and the one the run continued from ("" if
      /// none).
      std::size_t checkpoints_written = 0;
      std::string restored_from;
      /// `Output directory`, the field files listed in fields.pvd and
      /// whether plots are drawn (`Output/Plots`).
      std::string output_directory;
      std::size_t field_files = 0;
      bool        plots       = false;
    };

    /// Write @p report as summary.json to @p path, atomically: the entries
    /// of doc/outputs.md, without those of the loop for a dry run.
    void write_summary(const std::string &path, const RunReport &report);

    /// Print the final summary of a run to standard output: its model,
    /// how it ended, the curve's values and classes, bars, energies, the
    /// grip's holds, timings, checkpoints and the files written.
    void print_report(const RunReport &report);

    /// The one line that says which band a hybrid took and why
    /// (`Coupling/Enabled = true`).
    std::string coupling_line(const CouplingReport &coupling);

    /// The one line of the warning of @p check ("" if it did not fire).
    std::string far_field_warning_line(const FarFieldStrainReport &check);

    /// Print the one line of a dry run to standard output: the model's size,
    /// time step, set-up time and memory.
    void print_dry_run(const RunReport &report);
  } // namespace output
} // namespace ldemfem

#endif
