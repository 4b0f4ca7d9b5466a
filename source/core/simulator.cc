/**
 * @file
 * One specimen from its parameters to its files: the stages of
 * Simulator::run(). The model it steps is model::Model's, the checkpoints
 * RunCheckpoint's, the fields FieldSeries', the summary output::RunReport's.
 */

#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/core/coupling_band.h>
#include <ldemfem/core/far_field_calibration.h>
#include <ldemfem/core/field_series.h>
#include <ldemfem/core/memory_estimate.h>
#include <ldemfem/core/run_checkpoint.h>
#include <ldemfem/core/run_schedule.h>
#include <ldemfem/core/simulator.h>
#include <ldemfem/loading/displacement_history.h>
#include <ldemfem/loading/quasi_static_control.h>
#include <ldemfem/model/model.h>
#include <ldemfem/output/checkpoint.h>
#include <ldemfem/output/files.h>
#include <ldemfem/output/plots.h>
#include <ldemfem/output/progress.h>
#include <ldemfem/output/summary.h>
#include <ldemfem/postprocess/brittleness.h>
#include <ldemfem/postprocess/curve_characteristics.h>

#include <mpi.h>

#include <csignal>
#include <cstdlib>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace ldemfem
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    /// Resident set size of this process [bytes], from /proc; 0 if unknown.
    std::size_t
    resident_memory()
    {
      std::ifstream in("/proc/self/statm");
      std::size_t   pages_total = 0, pages_resident = 0;
      if (in >> pages_total >> pages_resident)
        return pages_resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
      return 0;
    }

    /// The signal (SIGINT, SIGTERM) that asked a running loop to stop; 0
    /// if none. Set by the handler below only while a loop runs.
    volatile std::sig_atomic_t stop_signal = 0;

    extern "C" void
    request_stop(const int signal)
    {
      stop_signal = signal;
    }

    /// Routes SIGINT and SIGTERM to request_stop() while it lives.
    class StopOnSignal
    {
    public:
      StopOnSignal()
      {
        stop_signal   = 0;
        previous_int  = std::signal(SIGINT, request_stop);
        previous_term = std::signal(SIGTERM, request_stop);
      }
      ~StopOnSignal()
      {
        std::signal(SIGINT, previous_int);
        std::signal(SIGTERM, previous_term);
      }

    private:
      void (*previous_int)(int);
      void (*previous_term)(int);
    };
  } // namespace

  bool
  is_root_process()
  {
    int initialised = 0, rank = 0;
    MPI_Initialized(&initialised);
    if (initialised)
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank == 0;
  }

  int
  n_processes()
  {
    int initialised = 0, size = 1;
    MPI_Initialized(&initialised);
    if (initialised)
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }

  unsigned int
  processes_on_this_machine()
  {
    if (n_processes() == 1)
      return 1;
    MPI_Comm here;
    MPI_Comm_split_type(
      MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &here);
    int size = 1;
    MPI_Comm_size(here, &size);
    MPI_Comm_free(&here);
    return static_cast<unsigned int>(size);
  }

  class Simulator::Impl
  {
  public:
    Impl(const Parameters &prm, const RunOptions &options)
      : prm(prm)
      , options(options)
      , start(Clock::now())
    {
      int initialised = 0, rank = 0;
      MPI_Initialized(&initialised);
      if (initialised)
      {
        MPI_Comm_rank(options.communicator, &rank);
        MPI_Comm_size(options.communicator, &n_ranks);
      }
      root = rank == 0;
    }

    // The stages of Simulator::run() and Simulator::dry_run().
    void choose_coupling_band();
    void calibrate_far_field_law();
    void build_model();
    void choose_time_step();
    void set_up_grip_control();
    void set_up_outputs();
    void write_parameters_file() const;
    void prepare_output_directory() const;
    void restore_checkpoint();
    void run_loading();
    void write_final_fields();
    void evaluate_results();
    void write_summary() const;
    void make_plots() const;
    void print_summary() const;
    void print_dry_run() const;

    const Parameters &prm;
    const RunOptions &options;

  private:
    double            expected_final_displacement(const double u,
                                                  const double peak,
                                                  const double peak_displacement,
                                                  const bool   past_peak) const;
    void              record_row(const output::CurveRow &row);
    void              stop_for_signal(const int signal);
    output::RunReport report() const;
    /// The hybrid's far field at the peak against its reference strain
    /// (doc/hybrid.md section 11).
    output::FarFieldStrainReport far_field_check() const;
    /// Rank 0's @p value on every rank (decisions taken from the clock or a
    /// signal, which ranks may see at different steps).
    int agreed(const int value) const;

    Clock::time_point start;
    /// MPI: whether this is rank 0 of RunOptions::communicator (it alone
    /// writes files and prints), and the number of ranks that share the
    /// lattice.
    bool root    = true;
    int  n_ranks = 1;

    /// `Coupling/Enabled = true`: the band and overlap it takes
    /// (choose_coupling_band()).
    std::optional<output::CouplingReport> coupling;
    /// `Coupling/Far field law = damage`: the far field's damage curve
    /// (empty: elastic).
    constitutive::DamageCurve far_field_law;
    /// The model the run steps.
    std::unique_ptr<model::Model> model;
    /// Time step [s], damping [1/s], the grip's rate [m/s] and ramp time
    /// [s], and the mean critical strain of the bars [-].
    double time_step = 0, damping = 0, rate = 0, ramp_time = 0, eps_p_mean = 0;
    /// `Loading/Control = quasi-static`: the grip's controller, and the
    /// steps between its checks (a 64th of its settling time).
    std::unique_ptr<loading::QuasiStaticControl> grip_control;
    std::size_t                                  grip_check_interval = 1;

    /// The state of the loading loop besides the model's, and its outputs.
    LoopState                            loop;
    std::unique_ptr<output::CurveWriter> curve_file;
    std::unique_ptr<FieldSeries>         fields;
    std::unique_ptr<RunCheckpoint>       checkpoints;
    /// The checkpoint the run continued from ("" if none).
    std::string restored_from;

    /// How the loop went: set-up and loop wall time [s], the set-up's
    /// memory [bytes], this process's steps, and its end.
    double      setup_time = 0, loop_time = 0;
    std::size_t setup_memory = 0, estimated_memory = 0, loop_steps = 0;
    bool        stepped = false, failed = false;
    double      last_u = 0, last_stress = 0;
    /// What the curve says (evaluate_results()).
    postprocess::CurveCharacteristics curve;
    postprocess::Brittleness          brittle{};
    double                            max_ke_ratio = 0;
  };

  /**
   * Refuse a model that will not fit (check_memory(), before anything is
   * allocated), then build it. Under MPI every rank holds the whole model:
   * the available memory is shared by the ranks on each machine
   * (RunOptions::ranks_on_machine), and the ranks of the run agree on the
   * least available and the most resident, so that all refuse alike.
   */
  void
  Simulator::Impl::build_model()
  {
    std::size_t resident  = resident_memory();
    std::size_t available = available_memory(options.ranks_on_machine);
    if (n_ranks > 1)
    {
      unsigned long long values[2] = {resident, ~0ULL - available};
      MPI_Allreduce(MPI_IN_PLACE,
                    values,
                    2,
                    MPI_UNSIGNED_LONG_LONG,
                    MPI_MAX,
                    options.communicator);
      resident  = values[0];
      available = ~0ULL - values[1];
    }
    check_memory(prm, resident, available);
    estimated_memory = resident + estimate_memory(prm).model_bytes;
    model = model::make_model(prm, options.communicator, far_field_law);
  }

  /**
   * `Coupling/Enabled = true`: the band and overlap of
   * ldemfem::choose_coupling_band() (the automatic band where `Lattice
   * height` is 0), said in one line (output::coupling_line()) and kept for
   * summary.json's `model.coupling`.
   */
  void
  Simulator::Impl::choose_coupling_band()
  {
    const CouplingParameters &c = prm.coupling;
    if (!c.enabled)
      return;
    const CouplingBand     band = coupling_band(prm);
    output::CouplingReport r;
    r.hybrid            = band.hybrid;
    r.automatic_band    = band.automatic_band;
    r.automatic_overlap = band.automatic_overlap;
    r.height_modules    = band.height_modules;
    r.band_modules      = band.band_modules;
    r.overlap_modules   = band.overlap_modules;
    r.lattice_height    = band.lattice_height;
    r.overlap_width     = band.overlap_width;
    r.far_field_law = c.far_field_law == CouplingParameters::FarFieldLaw::damage
                        ? "damage"
                        : "elastic";
    r.reason        = band.reason;
    coupling        = r;
    if (root && !options.quiet)
      std::cout << output::coupling_line(r) << std::endl;
  }

  /**
   * `Coupling/Far field law = damage`: the far field's curve, read from
   * `Coupling/Damage curve` or calibrated on the lattice
   * (calibrate_far_field(); the same bits on any number of ranks, so a
   * restart calibrates it again alike) and written to far-field-law.csv
   * and far-field-calibration.csv in the output directory.
   */
  void
  Simulator::Impl::calibrate_far_field_law()
  {
    const CouplingParameters &c = prm.coupling;
    if (!coupling || !coupling->hybrid
        || c.far_field_law != CouplingParameters::FarFieldLaw::damage)
      return;
    if (!c.damage_curve.empty())
    {
      far_field_law = constitutive::DamageCurve::read_csv(c.damage_curve);
      return;
    }
    const Clock::time_point   begin = Clock::now();
    const FarFieldCalibration calibration
      = calibrate_far_field(prm, options.communicator);
    far_field_law = calibration.curve;
    if (!root)
      return;
    write_far_field_calibration(calibration, prm.output_directory);
    if (!options.quiet)
      std::cout << "far field: damage law calibrated on a " << calibration.size
                << " m square in " << std::fixed << std::setprecision(1)
                << seconds_since(begin) << " s: d = " << std::setprecision(3)
                << calibration.curve.damages().back() << " at its peak strain "
                << std::defaultfloat << std::setprecision(4)
                << calibration.curve.strains().back() << " (E0 "
                << calibration.initial_modulus / 1e9 << " GPa, gauge "
                << calibration.gauge_modulus / 1e9
                << " GPa before damage; far-field-law.csv)" << std::endl;
  }

  int
  Simulator::Impl::agreed(const int value) const
  {
    int v = value;
    if (n_ranks > 1)
      MPI_Bcast(&v, 1, MPI_INT, 0, options.communicator);
    return v;
  }

  void
  Simulator::Impl::choose_time_step()
  {
    time_step = stable_time_step(prm, model->max_frequency_bound());
    damping   = damping_coefficient(prm);
    model->set_time_step(time_step, damping);
    rate      = grip_rate(prm);
    ramp_time = ldemfem::ramp_time(prm);
    eps_p_mean
      = constitutive::critical_strain(prm.material.mean_fracture_energy,
                                      prm.material.characteristic_length,
                                      prm.material.youngs_modulus);
    setup_time   = seconds_since(start);
    setup_memory = resident_memory();
  }

  /**
   * `Loading/Control = quasi-static`: the controller of the grip
   * (loading::QuasiStaticControl) on the displacement history of the
   * constant rate, with the specimen's mass, `Hold kinetic fraction`, the
   * settling time \f$4 H / c\f$ (the period of the slowest axial mode, the
   * one the damping is set by) and a longest hold of 100 settling times
   * (the damping removes \f$1 - e^{-4 \pi \xi}\f$ of the vibration energy in
   * each: a guard that only a model without damping would reach). Checked
   * every 64th of the settling time.
   */
  void
  Simulator::Impl::set_up_grip_control()
  {
    if (prm.loading.control != LoadingParameters::Control::quasi_static)
      return;
    loading::QuasiStaticControl::Settings settings;
    settings.specimen_mass    = model->mass();
    settings.kinetic_fraction = prm.loading.hold_kinetic_fraction;
    settings.settling_time    = ldemfem::settling_time(prm);
    settings.longest_hold     = 100.0 * settings.settling_time;
    grip_control              = std::make_unique<loading::QuasiStaticControl>(
      loading::DisplacementHistory(rate, ramp_time), settings);
    grip_check_interval = std::max<std::size_t>(
      1, std::llround(settings.settling_time / (64.0 * time_step)));
  }

  /// The field outputs, every `Output/Field interval` (0: a tenth of the
  /// expected displacement at failure), and the checkpoints.
  void
  Simulator::Impl::set_up_outputs()
  {
    const double interval
      = prm.output.field_interval > 0
          ? prm.output.field_interval
          : 0.1 * expected_final_displacement(0, 0, 0, false);
    loop.next_field = interval;
    fields
      = std::make_unique<FieldSeries>(prm.output_directory, *model, interval);
    checkpoints
      = std::make_unique<RunCheckpoint>(prm, *model, grip_control.get());
  }

  /// Create the output directory and write parameters.prm.
  void
  Simulator::Impl::write_parameters_file() const
  {
    if (!root)
      return;
    output::create_directory(prm.output_directory);
    std::ostringstream out;
    write_parameters(prm, out);
    output::write_file_atomically(prm.output_directory + "/parameters.prm",
                                  out.str());
  }

  /**
   * Create the output directory and write parameters.prm. A run that steps
   * also removes what an earlier run in the same directory left and this
   * one would not overwrite at once: summary.json (so that a killed run is
   * never taken for a finished one), the fields, curve.png, damage.png and
   * its checkpoints.
   */
  void
  Simulator::Impl::prepare_output_directory() const
  {
    namespace fs = std::filesystem;
    if (!root)
      return;
    write_parameters_file();
    std::error_code ec;
    for (const char *name : {"summary.json", "curve.png", "damage.png"})
      fs::remove(prm.output_directory + "/" + name, ec);
    fields->clear_directory();
    // Checkpoints of an earlier run here would be taken for this one's.
    for (const std::string &path :
         output::list_checkpoints(prm.output_directory))
      fs::remove(path, ec);
  }

  /**
   * Continue from the newest checkpoint of `Output directory`
   * (RunCheckpoint::restore()): the fields as they were then
   * (FieldSeries::restore()), and what the interrupted run wrote after it
   * removed (summary.json, plots).
   */
  void
  Simulator::Impl::restore_checkpoint()
  {
    namespace fs  = std::filesystem;
    restored_from = checkpoints->restore(loop);
    // Every rank has read the checkpoint; rank 0 tidies the directory.
    write_parameters_file();
    if (root)
    {
      std::error_code ec;
      for (const char *name : {"summary.json", "curve.png", "damage.png"})
        fs::remove(prm.output_directory + "/" + name, ec);
    }
    fields->restore(loop);
    if (root && !options.quiet)
      std::printf("ldemfem: continuing from %s (step %zu, u = %.4g um)\n",
                  restored_from.c_str(),
                  loop.step,
                  model->dynamics().scalar_state().displacement * 1e6);
  }

  void
  Simulator::Impl::write_final_fields()
  {
    fields->write_final(loop, last_u, last_stress);
  }

  void
  Simulator::Impl::make_plots() const
  {
    if (prm.output.plots && root)
      output::run_plot_script("plot_run.py",
                              {prm.output_directory},
                              options.quiet);
  }

  /**
   * The heuristic behind the time left of the progress line (and the
   * automatic field interval): the run ends at \f$u_c + w\f$, where
   * \f$u_c\f$ is the displacement at the peak, \f$5 \bar\varepsilon_p H\f$
   * until the stress has fallen below 90 % of the peak so far and the
   * observed one after that, and \f$w = 2 \mu(G_f) / \sigma\f$ the crack
   * opening of a linear softening law, with \f$\sigma\f$ the peak so far
   * (at least \f$E \bar\varepsilon_p\f$). With `Final displacement` set,
   * that. [m]
   */
  double
  Simulator::Impl::expected_final_displacement(const double u,
                                               const double peak,
                                               const double peak_displacement,
                                               const bool   past_peak) const
  {
    if (prm.loading.final_displacement > 0)
      return prm.loading.final_displacement;
    const MaterialParameters &m   = prm.material;
    const double              u_c = past_peak
                                      ? peak_displacement
                                      : std::max(u, 5.0 * eps_p_mean * prm.specimen.height);
    const double sigma = std::max(peak, m.youngs_modulus * eps_p_mean);
    return u_c + 2.0 * m.mean_fracture_energy / sigma;
  }

  void
  Simulator::Impl::record_row(const output::CurveRow &row)
  {
    if (curve_file)
      curve_file->add_row(row);
    loop.curve.push_back(row);
  }

  /**
   * The explicit loop: the grip's displacement (the constant rate's
   * history, or the quasi-static controller's), one step of the model, the
   * support's stress and the peak, then what is due: a row of curve.csv
   * (and timing.csv), the grip's check, fields, the progress line, a
   * checkpoint; until the final displacement, complete failure or a signal.
   */
  void
  Simulator::Impl::run_loading()
  {
    const loading::DisplacementHistory history(rate, ramp_time);
    output::ProgressReporter           progress(options.quiet || !root,
                                      prm.output.progress_interval);

    // curve.csv anew: the rows restored from a checkpoint (none for a fresh
    // run), then the new ones.
    {
      std::vector<output::CurveRow> rows;
      rows.swap(loop.curve);
      if (root)
        curve_file = std::make_unique<output::CurveWriter>(prm.output_directory
                                                           + "/curve.csv");
      for (const output::CurveRow &row : rows)
        record_row(row);
    }

    // A row of curve.csv every (mean eps_p * H / 400) of displacement, and
    // the final displacement or the safety stop of a run to failure.
    const std::size_t interval
      = curve_interval(prm, eps_p_mean, rate, time_step);
    const double u_limit
      = displacement_limit(prm, eps_p_mean, model->lattice().module_area.phi);
    // Whether step s ends with a curve row, and with a check of the grip.
    const auto row_due
      = [interval](const std::size_t s) { return s % interval == 0; };
    const auto check_due = [this](const std::size_t s)
    { return grip_control && s % grip_check_interval == 0; };

    // SIGINT or SIGTERM (Ctrl-C, a batch system's notice): checkpoint and
    // stop, so that --restart continues where the run was.
    const StopOnSignal stop_on_signal;

    // timing.csv (Output/Timing): the loop's own wall time per curve row,
    // flushed row by row so that a long run can be watched.
    std::ofstream timing_file;
    if (root && prm.output.timing)
    {
      timing_file.open(prm.output_directory + "/timing.csv");
      timing_file << "step,loop_seconds,damaged_bars,broken_bars\n"
                  << std::setprecision(9);
    }

    time_integration::LatticeDynamics &dynamics = model->dynamics();
    const bool                         hybrid   = coupling && coupling->hybrid;
    bool                               peak_since_row = false;
    const Clock::time_point            loop_start     = Clock::now();
    const std::size_t                  first_step     = loop.step;
    progress.start_at(loop.step, dynamics.scalar_state().displacement);
    checkpoints->start_clock();
    double u = 0.0, stress = 0.0;
    for (;;)
    {
      const double t = (loop.step + 1) * time_step;
      if (grip_control)
      {
        if (grip_control->held())
          grip_control->count_held_step();
        u = grip_control->displacement(t);
      }
      else
        u = history.displacement(t);
      // The step sums the bars' energies on its way if a curve row or the
      // grip's check will want them (below; the same numbers either way).
      if (row_due(loop.step + 1) || check_due(loop.step + 1))
        model->request_energies();
      model->step(u);
      ++loop.step;

      stress = model->support_stress();
      const bool past_peak_failure
        = dynamics.bar_counts().broken > 0
          && postprocess::has_failed(loop.peak, stress);
      const bool done = u >= u_limit || past_peak_failure;
      if (stress > loop.peak)
      {
        peak_since_row         = true;
        loop.peak              = stress;
        loop.peak_displacement = u;
        for (std::size_t p = 0; p < model->n_platens(); ++p)
          loop.peak_rotation[p] = model->platen_rotation(p);
      }

      // The energies, once, if a curve row or the grip's check needs them.
      const bool                 check_grip = check_due(loop.step) && !done;
      const bool                 record     = row_due(loop.step) || done;
      time_integration::Energies e;
      if (record || check_grip)
        e = model->energies();
      if (check_grip)
        grip_control->update(t, u, e.kinetic, e.elastic);
      if (record)
      {
        // A hybrid's far field at the peak (the same rows on every rank:
        // the stress is).
        if (peak_since_row && hybrid)
          loop.far_field_strain_at_peak = model->far_field_strain();
        peak_since_row = false;
        const auto &c  = dynamics.bar_counts();
        if (timing_file)
          timing_file << loop.step << ',' << seconds_since(loop_start) << ','
                      << c.damaged << ',' << c.broken << std::endl;
        record_row({dynamics.time(),
                    u,
                    stress,
                    c.damaged,
                    c.broken,
                    e.external_work,
                    e.elastic,
                    e.kinetic,
                    e.damping,
                    e.fracture});
      }
      if (!done)
        fields->write_if_due(loop, u, stress);
      if (done || progress.due())
        progress.report({loop.step,
                         u,
                         stress,
                         loop.peak,
                         dynamics.bar_counts().broken,
                         expected_final_displacement(u,
                                                     loop.peak,
                                                     loop.peak_displacement,
                                                     stress < 0.9 * loop.peak)},
                        done);
      if (done)
      {
        failed = past_peak_failure;
        break;
      }
      // The clock and signals may differ between ranks: rank 0 decides
      // (one broadcast: the signal, and whether a checkpoint is due).
      const int decision
        = agreed(stop_signal * 2 + (checkpoints->due(loop.step) ? 1 : 0));
      const int signal = decision / 2;
      if (decision % 2 != 0 || signal != 0)
        checkpoints->write(loop);
      if (signal != 0)
      {
        progress.finish();
        stop_for_signal(signal);
      }
    }
    loop_time   = seconds_since(loop_start);
    loop_steps  = loop.step - first_step;
    last_u      = u;
    last_stress = stress;
    stepped     = true;
    curve_file.reset();
    progress.finish();
  }

  /// Stop the run after the checkpoint a signal asked for (RunInterrupted).
  void
  Simulator::Impl::stop_for_signal(const int signal)
  {
    throw RunInterrupted(
      std::string(signal == SIGINT ? "interrupted (SIGINT)"
                                   : "terminated (SIGTERM)")
      + " at step " + std::to_string(loop.step) + ": checkpoint "
      + prm.output_directory + "/" + output::checkpoint_file_name(loop.step)
      + " written; continue with ldemfem --restart " + prm.output_directory);
  }

  void
  Simulator::Impl::evaluate_results()
  {
    std::vector<double> u, s;
    for (const output::CurveRow &row : loop.curve)
    {
      u.push_back(row.displacement);
      s.push_back(row.stress);
    }
    curve = postprocess::characterize_curve(u, s);
    // Quasi-static check: kinetic over elastic energy on the loading branch,
    // from a quarter of the peak stress (before that the ramp dominates) to
    // the peak.
    for (std::size_t i = 0; i <= curve.peak_index; ++i)
    {
      const output::CurveRow &row = loop.curve[i];
      if (row.stress >= 0.25 * curve.sigma_p)
        max_ke_ratio = std::max(max_ke_ratio,
                                row.elastic_energy > 0
                                  ? row.kinetic_energy / row.elastic_energy
                                  : 0.0);
    }
    const MaterialParameters &m = prm.material;
    brittle                     = postprocess::brittleness(curve.sigma_p,
                                       m.mean_fracture_energy,
                                       m.youngs_modulus,
                                       prm.specimen.effective_neck_width(),
                                       m.characteristic_length);
  }

  /// What the run reports: the model once it is built, the loop's results
  /// once it has run.
  output::RunReport
  Simulator::Impl::report() const
  {
    const lattice::Lattice                  &lattice  = model->lattice();
    const time_integration::LatticeDynamics &dynamics = model->dynamics();
    const model::FarFieldCounts              fe = model->far_field_counts();
    output::RunReport                        r;
    r.model.modules
      = {{lattice.grid().n_x, lattice.grid().n_y, lattice.grid().n_z}};
    r.model.module_size                 = lattice.grid().module_size;
    r.model.nodes                       = lattice.n_module_nodes();
    r.model.bars                        = lattice.n_module_bars();
    r.model.platen_nodes                = lattice.n_nodes() - r.model.nodes;
    r.model.platen_links                = lattice.n_bars() - r.model.bars;
    r.model.fe_cells                    = fe.cells;
    r.model.fe_dofs                     = fe.dofs;
    r.model.bridged_nodes               = fe.bridged_nodes;
    r.model.lattice_bytes               = lattice.memory_consumption();
    r.model.resident_bytes_after_setup  = setup_memory;
    r.model.estimated_bytes_after_setup = estimated_memory;
    r.model.mpi_ranks                   = n_ranks;
    r.model.threads_per_rank            = dynamics.n_threads();
    r.time_step                         = time_step;
    r.damping                           = damping;
    r.displacement_rate                 = rate;
    r.ramp_time                         = ramp_time;
    r.loading_control
      = prm.loading.control == LoadingParameters::Control::quasi_static
          ? "quasi-static"
          : "constant rate";
    r.fracture_energy_realised = model->realised_fracture_energy();
    r.setup_seconds            = setup_time;
    r.coupling                 = coupling;
    if (!stepped)
      return r;

    r.stepped             = true;
    r.steps               = loop.step;
    r.loop_steps          = loop_steps;
    r.loop_seconds        = loop_time;
    r.wall_seconds        = seconds_since(start);
    r.mpi_seconds         = dynamics.communication_seconds();
    r.hybrid_step_seconds = model->step_seconds();
    r.final_displacement
      = loop.curve.empty() ? 0.0 : loop.curve.back().displacement;
    r.failed      = failed;
    r.curve       = curve;
    r.brittleness = brittle;
    r.bars        = dynamics.bar_counts();
    if (!loop.curve.empty())
    {
      const output::CurveRow &last = loop.curve.back();
      r.energies.external_work     = last.external_work;
      r.energies.elastic           = last.elastic_energy;
      r.energies.kinetic           = last.kinetic_energy;
      r.energies.damping           = last.damping_energy;
      r.energies.fracture          = last.fracture_energy;
    }
    r.max_kinetic_over_elastic_before_peak = max_ke_ratio;
    if (model->n_platens() > 0)
      r.platen_rotation_at_peak = loop.peak_rotation;
    if (coupling && coupling->hybrid)
      r.far_field_strain = far_field_check();
    if (grip_control)
      r.grip_holds
        = output::GripHoldsReport{grip_control.get(), grip_check_interval};
    r.checkpoints_written = checkpoints->n_written();
    r.restored_from       = restored_from;
    r.output_directory    = prm.output_directory;
    r.field_files         = fields->n_files();
    r.plots               = prm.output.plots;
    return r;
  }

  /**
   * The far field's largest principal strain at the peak
   * (LoopState::far_field_strain_at_peak) against the strain at which the
   * lattice would do what the far field cannot: an elastic far field
   * against the bars' mean first-damage strain \f$\bar\varepsilon_p\f$,
   * a damaged one against its calibrated curve's last strain (the
   * calibration's peak); warned above #far_field_warning_fraction of it
   * (doc/hybrid.md section 11).
   */
  output::FarFieldStrainReport
  Simulator::Impl::far_field_check() const
  {
    output::FarFieldStrainReport f;
    f.at_peak = loop.far_field_strain_at_peak;
    if (far_field_law.empty())
    {
      f.reference      = eps_p_mean;
      f.reference_kind = "first_damage";
      f.fraction       = far_field_warning_fraction_elastic;
    }
    else
    {
      f.reference      = far_field_law.strains().back();
      f.reference_kind = "calibrated_peak";
      f.fraction       = far_field_warning_fraction_damage;
    }
    f.warning = f.at_peak > f.fraction * f.reference;
    return f;
  }

  void
  Simulator::Impl::write_summary() const
  {
    if (root)
      output::write_summary(prm.output_directory + "/summary.json", report());
  }

  void
  Simulator::Impl::print_summary() const
  {
    if (!root)
      return;
    const output::RunReport r = report();
    if (!options.quiet)
      output::print_report(r);
    // A warning is printed whatever --quiet says, on stderr.
    if (r.far_field_strain && r.far_field_strain->warning)
    {
      std::fflush(stdout);
      std::fprintf(stderr,
                   "%s\n",
                   output::far_field_warning_line(*r.far_field_strain).c_str());
    }
  }

  void
  Simulator::Impl::print_dry_run() const
  {
    if (root && !options.quiet)
      output::print_dry_run(report());
  }

  Simulator::Simulator(const Parameters &prm, const RunOptions &options)
    : impl(std::make_unique<Impl>(prm, options))
  {
  }

  Simulator::~Simulator() = default;

  void
  Simulator::dry_run()
  {
    impl->choose_coupling_band();
    impl->build_model();
    impl->choose_time_step();
    impl->set_up_grip_control();
    impl->write_parameters_file();
    impl->write_summary();
    impl->print_dry_run();
  }

  void
  Simulator::run()
  {
    impl->choose_coupling_band();
    impl->calibrate_far_field_law();
    impl->build_model();
    impl->choose_time_step();
    impl->set_up_grip_control();
    impl->set_up_outputs();
    if (impl->options.restart)
      impl->restore_checkpoint();
    else
      impl->prepare_output_directory();
    impl->run_loading();
    impl->write_final_fields();
    impl->evaluate_results();
    impl->write_summary();
    impl->make_plots();
    impl->print_summary();
  }
} // namespace ldemfem
