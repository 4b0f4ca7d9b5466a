/**
 * @file
 * Save and restore of the scalars of LatticeDynamics that are not public
 * (for checkpoints), kept apart from lattice_dynamics.cc.
 */

#include <ldemfem/time_integration/lattice_dynamics.h>

#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace time_integration
  {
    LatticeDynamics::ScalarState
    LatticeDynamics::scalar_state() const
    {
      require_completed_step("scalar_state()");
      ScalarState state;
      state.time          = current_time;
      state.displacement  = displacement;
      state.external_work = work.external_work;
      state.damping       = work.damping;
      return state;
    }

    void
    LatticeDynamics::set_scalar_state(const ScalarState &state)
    {
      require_completed_step("set_scalar_state()");
      current_time       = state.time;
      displacement       = state.displacement;
      work.external_work = state.external_work;
      work.damping       = state.damping;
    }

    std::vector<double>
    LatticeDynamics::platen_state() const
    {
      std::vector<double> state;
      for (const TiltingPlaten &p : platens)
        state.insert(state.end(), {p.rotation, p.spin, p.moment});
      return state;
    }

    void
    LatticeDynamics::set_platen_state(const std::vector<double> &state)
    {
      if (state.size() != 3 * platens.size())
        throw std::invalid_argument(
          "the platen state has " + std::to_string(state.size())
          + " values, expected " + std::to_string(3 * platens.size()));
      for (std::size_t p = 0; p < platens.size(); ++p)
      {
        platens[p].rotation = state[3 * p];
        platens[p].spin     = state[3 * p + 1];
        platens[p].moment   = state[3 * p + 2];
      }
    }
  } // namespace time_integration
} // namespace ldemfem
