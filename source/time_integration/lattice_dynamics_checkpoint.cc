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
  } // namespace time_integration
} // namespace ldemfem
