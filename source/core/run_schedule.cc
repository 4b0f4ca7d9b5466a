#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/core/run_schedule.h>

#include <algorithm>
#include <cmath>

namespace ldemfem
{
  double
  wave_speed(const Parameters &prm)
  {
    return std::sqrt(prm.material.youngs_modulus / prm.material.density);
  }

  double
  stable_time_step(const Parameters &prm, const double max_frequency)
  {
    return prm.time_integration.time_step_factor * 2.0 / max_frequency;
  }

  double
  damping_coefficient(const Parameters &prm)
  {
    const double omega_1 = M_PI * wave_speed(prm) / (2.0 * prm.specimen.height);
    return 2.0 * prm.time_integration.damping_ratio * omega_1;
  }

  double
  settling_time(const Parameters &prm)
  {
    return 4.0 * prm.specimen.height / wave_speed(prm);
  }

  double
  grip_rate(const Parameters &prm)
  {
    return prm.loading.displacement_rate > 0
             ? prm.loading.displacement_rate
             : prm.loading.strain_rate * prm.specimen.height;
  }

  double
  ramp_time(const Parameters &prm)
  {
    return prm.loading.ramp_time > 0 ? prm.loading.ramp_time
                                     : settling_time(prm);
  }

  std::size_t
  curve_interval(const Parameters &prm,
                 const double      eps_p,
                 const double      rate,
                 const double      time_step)
  {
    return prm.output.curve_interval > 0
             ? prm.output.curve_interval
             : std::max<std::size_t>(1,
                                     std::llround(eps_p * prm.specimen.height
                                                  / 400.0
                                                  / (rate * time_step)));
  }

  double
  displacement_limit(const Parameters &prm,
                     const double      eps_p,
                     const double      phi)
  {
    return prm.loading.final_displacement > 0
             ? prm.loading.final_displacement
             : 2.0 * eps_p
                 * constitutive::limit_strain_ratio(
                   prm.material.characteristic_length,
                   phi,
                   prm.lattice.module_size)
                 * prm.specimen.height;
  }
} // namespace ldemfem
