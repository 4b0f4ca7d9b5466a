#include <ldemfem/core/run_checkpoint.h>
#include <ldemfem/core/simulator.h>
#include <ldemfem/core/study.h>
#include <ldemfem/loading/quasi_static_control.h>
#include <ldemfem/model/model.h>
#include <ldemfem/output/checkpoint.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>

namespace ldemfem
{
  namespace
  {
    using ScalarState = time_integration::LatticeDynamics::ScalarState;
    using GripState   = loading::QuasiStaticControl::State;

    std::string
    parameters_text(const Parameters &prm)
    {
      std::ostringstream out;
      write_parameters(prm, out);
      return out.str();
    }

    // The entries of several values, each value a named field, in their
    // order in the entry (State: const or not).

    /// `dynamics`: time, grip displacement, external work, damping work.
    template <typename State>
    auto
    dynamics_values(State &s)
    {
      return std::array<decltype(&s.time), 4>{
        {&s.time, &s.displacement, &s.external_work, &s.damping}};
    }

    /// `loop`: the peak stress, its displacement, the next field output's
    /// displacement, the lower and upper platen rotations at the peak.
    template <typename State>
    auto
    loop_values(State &s)
    {
      return std::array<decltype(&s.peak), 5>{{&s.peak,
                                               &s.peak_displacement,
                                               &s.next_field,
                                               &s.peak_rotation[0],
                                               &s.peak_rotation[1]}};
    }

    /// The grip controller's reals, each an entry of its own.
    template <typename State>
    auto
    grip_control_values(State &s)
    {
      using Value = decltype(&s.resume_time);
      return std::array<std::pair<const char *, Value>, 6>{
        {{"grip_control.resume_time", &s.resume_time},
         {"grip_control.resume_displacement", &s.resume_displacement},
         {"grip_control.hold_start", &s.hold_start},
         {"grip_control.hold_displacement", &s.hold_displacement},
         {"grip_control.last_unstable", &s.last_unstable},
         {"grip_control.largest_elastic", &s.largest_elastic}}};
    }

    /// `curve`: the columns of curve.csv, this many per row, in their order.
    constexpr std::size_t curve_columns = 10;

    void
    append(std::vector<double> &values, const output::CurveRow &row)
    {
      values.insert(values.end(),
                    {row.time,
                     row.displacement,
                     row.stress,
                     static_cast<double>(row.damaged_bars),
                     static_cast<double>(row.broken_bars),
                     row.external_work,
                     row.elastic_energy,
                     row.kinetic_energy,
                     row.damping_energy,
                     row.fracture_energy});
    }

    output::CurveRow
    curve_row(const double *v)
    {
      return {v[0],
              v[1],
              v[2],
              static_cast<std::size_t>(v[3]),
              static_cast<std::size_t>(v[4]),
              v[5],
              v[6],
              v[7],
              v[8],
              v[9]};
    }

    /// `grip_control.holds`: start, end, displacement, forced (0 or 1), per
    /// ended hold.
    constexpr std::size_t hold_values = 4;
  } // namespace

  RunCheckpoint::RunCheckpoint(const Parameters                  &prm,
                               model::Model                      &model,
                               loading::QuasiStaticControl *const grip_control)
    : prm(prm)
    , model(model)
    , grip_control(grip_control)
    , last_time(Clock::now())
  {
  }

  void
  RunCheckpoint::start_clock()
  {
    last_time = Clock::now();
  }

  bool
  RunCheckpoint::due(const std::size_t step) const
  {
    const OutputParameters &o = prm.output;
    if (o.checkpoint_interval > 0 && step % o.checkpoint_interval == 0)
      return true;
    return o.checkpoint_wall_interval > 0
           && std::chrono::duration<double>(Clock::now() - last_time).count()
                >= 60.0 * o.checkpoint_wall_interval;
  }

  /**
   * checkpoint-NNNNNNNNNN.h5 of the state after step `loop.step`: the
   * dynamics (position, velocity, force, kappa and the scalars of
   * LatticeDynamics::ScalarState) and the platens' state, the loop
   * (LoopState), the grip's controller, the bar and node counts, the
   * model's own state (model::Model::save_state(): a hybrid's far fields
   * and coupling),
   * and the model identity (model_identity()) with the full parameters.prm.
   */
  void
  RunCheckpoint::write(const LoopState &loop)
  {
    time_integration::LatticeDynamics &dynamics = model.dynamics();
    dynamics.gather_state();
    ++written;
    last_time = Clock::now();
    output::Checkpoint c;
    model.save_state(c.reals);
    if (!model.is_root())
      return;
    c.texts["identity"]       = model_identity(prm);
    c.texts["parameters.prm"] = parameters_text(prm);
    c.integers["step"]        = {loop.step};
    c.integers["model_size"]
      = {dynamics.lattice.n_nodes(), dynamics.lattice.n_bars()};
    c.integers["last_field_step"] = {loop.last_field_step};
    // The model's arrays are written from where they are, not copied.
    for (const auto &[name, values] :
         std::map<std::string, const std::vector<double> *>{
           {"position", &dynamics.position},
           {"velocity", &dynamics.velocity},
           {"force", &dynamics.force},
           {"kappa", &dynamics.bar_states().kappa()}})
      c.borrowed_reals[name] = {values->data(), values->size()};
    const ScalarState d = dynamics.scalar_state();
    for (const double *value : dynamics_values(d))
      c.reals["dynamics"].push_back(*value);
    for (const double *value : loop_values(loop))
      c.reals["loop"].push_back(*value);
    c.reals["platens"] = dynamics.platen_state();
    if (grip_control)
    {
      const GripState &state = grip_control->state();
      for (const auto &[name, value] : grip_control_values(state))
        c.reals[name] = {*value};
      c.integers["grip_control.held"]       = {state.held ? 1u : 0u};
      c.integers["grip_control.held_steps"] = {state.held_steps};
      auto &holds                           = c.reals["grip_control.holds"];
      for (const auto &h : state.holds)
        holds.insert(holds.end(),
                     {h.start, h.end, h.displacement, h.forced ? 1.0 : 0.0});
    }
    auto &rows = c.reals["curve"];
    rows.reserve(loop.curve.size() * curve_columns);
    for (const output::CurveRow &row : loop.curve)
      append(rows, row);
    c.reals["field_times"]              = loop.field_times;
    c.reals["far_field_strain_at_peak"] = {loop.far_field_strain_at_peak};

    output::write_checkpoint(prm.output_directory + "/"
                               + output::checkpoint_file_name(loop.step),
                             c);
    output::remove_old_checkpoints(prm.output_directory, 2);
  }

  /**
   * Refuses the checkpoint if it has no parameters.prm, or one that this
   * version reads into another model_identity() than this run's, a
   * model size other than this model's, an array of another size, or an
   * entry of the loop, the platens, the grip's controller or the hybrid
   * that is missing or of the wrong size.
   */
  std::string
  RunCheckpoint::restore(LoopState &loop)
  {
    time_integration::LatticeDynamics &dynamics = model.dynamics();
    const std::string                  dir      = prm.output_directory;
    const std::vector<std::string>     found    = output::list_checkpoints(dir);
    if (found.empty())
      throw InputError("--restart " + dir
                       + ": no checkpoint (checkpoint-*.h5) to continue "
                         "from");
    const std::string path = found.back();
    const std::string other
      = found.size() > 1 ? "; remove it to continue from the previous one, "
                             + found[found.size() - 2]
                         : "";
    // The model's arrays are read into place (the forces into a copy, set
    // after update_forces() below), not held twice.
    std::vector<double> saved_force(dynamics.force.size());
    std::map<std::string, std::vector<double> *> in_place{
      {"position", &dynamics.position},
      {"velocity", &dynamics.velocity},
      {"force", &saved_force},
      {"kappa", &dynamics.bar_states().kappa_in_place()}};
    output::Checkpoint c;
    try
    {
      c = output::read_checkpoint(path, in_place);
    }
    catch (const output::CheckpointError &e)
    {
      throw InputError(std::string(e.what()) + other);
    }
    const auto bad = [&](const std::string &what) {
      return InputError("checkpoint '" + path + "' is corrupt: " + what
                        + other);
    };
    if (c.texts.count("parameters.prm") == 0)
      throw bad("it has no parameters.prm");
    // The checkpoint's parameters read by this version, so that a version
    // that documents a parameter otherwise, sets another default, or adds
    // a parameter (at its default) still continues the run.
    const std::string difference
      = parameter_difference(model_identity(
                               read_parameters_text(c.texts["parameters.prm"],
                                                    path + ":parameters.prm")),
                             model_identity(prm));
    if (!difference.empty())
      throw InputError("checkpoint '" + path
                       + "' was made with other parameters (" + difference
                       + "): restart with the parameters.prm it was made "
                         "with");
    const auto &model_size = c.integers["model_size"];
    if (model_size.size() != 2 || model_size[0] != dynamics.lattice.n_nodes()
        || model_size[1] != dynamics.lattice.n_bars())
      throw bad("its model size differs from this model's");
    // read_checkpoint() returns in c.reals what it could not read in place:
    // the arrays of another size, or none.
    for (const auto &[name, to] : in_place)
      if (c.reals.count(name) > 0)
        throw bad(name + " has " + std::to_string(c.reals[name].size())
                  + " values, expected " + std::to_string(to->size()));
    const auto &step       = c.integers["step"];
    const auto &field_step = c.integers["last_field_step"];
    const auto &scalars    = c.reals["dynamics"];
    const auto &loop_entry = c.reals["loop"];
    const auto &rows       = c.reals["curve"];
    ScalarState d;
    if (step.size() != 1 || field_step.size() != 1
        || scalars.size() != dynamics_values(d).size()
        || loop_entry.size() != loop_values(loop).size()
        || rows.size() % curve_columns != 0)
      throw bad("the loop state is incomplete");

    {
      std::size_t i = 0;
      for (double *value : dynamics_values(d))
        *value = scalars[i++];
    }
    dynamics.set_scalar_state(d);
    dynamics.update_forces();
    std::copy(saved_force.begin(), saved_force.end(), dynamics.force.begin());
    std::vector<double>().swap(saved_force);
    try
    {
      dynamics.set_platen_state(c.reals["platens"]);
    }
    catch (const std::invalid_argument &e)
    {
      throw bad(e.what());
    }
    if (grip_control)
    {
      // Named fields, each refused alone if missing.
      GripState state;
      for (const auto &[name, value] : grip_control_values(state))
      {
        const auto entry = c.reals.find(name);
        if (entry == c.reals.end() || entry->second.size() != 1)
          throw bad(std::string("the grip control's ") + name + " is missing");
        *value = entry->second[0];
      }
      for (const char *name : {"grip_control.held", "grip_control.held_steps"})
      {
        const auto entry = c.integers.find(name);
        if (entry == c.integers.end() || entry->second.size() != 1)
          throw bad(std::string("the grip control's ") + name + " is missing");
      }
      state.held       = c.integers["grip_control.held"][0] != 0;
      state.held_steps = c.integers["grip_control.held_steps"][0];
      const auto holds = c.reals.find("grip_control.holds");
      if (holds == c.reals.end() || holds->second.size() % hold_values != 0)
        throw bad("the grip control's grip_control.holds is missing");
      for (std::size_t i = 0; i < holds->second.size(); i += hold_values)
        state.holds.push_back({holds->second[i],
                               holds->second[i + 1],
                               holds->second[i + 2],
                               holds->second[i + 3] != 0.0});
      grip_control->set_state(state);
    }
    try
    {
      model.restore_state(c.reals);
    }
    catch (const std::invalid_argument &e)
    {
      throw bad(e.what());
    }

    loop.step            = step[0];
    loop.last_field_step = field_step[0];
    {
      std::size_t i = 0;
      for (double *value : loop_values(loop))
        *value = loop_entry[i++];
    }
    loop.curve.clear();
    for (std::size_t r = 0; r < rows.size(); r += curve_columns)
      loop.curve.push_back(curve_row(rows.data() + r));
    loop.field_times = c.reals["field_times"];
    // Absent from checkpoints written before it was kept: 0.
    const std::vector<double> &far = c.reals["far_field_strain_at_peak"];
    loop.far_field_strain_at_peak  = far.empty() ? 0.0 : far[0];
    return path;
  }
} // namespace ldemfem
