#ifndef ldemfem_core_run_schedule_h
#define ldemfem_core_run_schedule_h

#include <ldemfem/core/parameters.h>

#include <cstddef>

/**
 * @file
 * The numbers a loading run is scheduled by, from its parameters: the time
 * step, the damping, the grip's rate and ramp, the settling time, the
 * curve's sampling interval and the safety stop. One definition each, used
 * by the simulator (Simulator) and by the far field's calibration on the
 * lattice (calibrate_far_field(), which passes its own Parameters: its
 * specimen, rate and zero ramp and final displacement). H below is
 * `Specimen/Height` [m], E and \f$\rho\f$ the material's Young's modulus
 * [Pa] and density [kg/m^3].
 */

namespace ldemfem
{
  /// The bar wave speed \f$c = \sqrt{E / \rho}\f$ [m/s].
  double wave_speed(const Parameters &prm);

  /**
   * The stable time step \f$\Delta t = f \cdot 2 / \omega_{max}\f$ [s], f =
   * `Time integration/Time step factor` [-], @p max_frequency
   * \f$\omega_{max}\f$ [rad/s] a bound of the model's highest angular
   * frequency (model::Model::max_frequency_bound()).
   */
  double stable_time_step(const Parameters &prm, const double max_frequency);

  /**
   * The mass-proportional damping coefficient \f$c_d = 2 \xi \omega_1\f$
   * [1/s], \f$\omega_1 = \pi c / (2 H)\f$ [rad/s] (the slowest axial mode),
   * \f$\xi\f$ = `Time integration/Damping ratio` [-].
   */
  double damping_coefficient(const Parameters &prm);

  /// The settling time \f$4 H / c\f$ [s]: the period of the slowest axial
  /// mode, the one the damping is set by.
  double settling_time(const Parameters &prm);

  /// The grip's rate [m/s]: `Loading/Displacement rate` if > 0, else
  /// `Loading/Strain rate` [1/s] times H.
  double grip_rate(const Parameters &prm);

  /// The ramp time [s] of the grip's displacement history: `Loading/Ramp
  /// time` if > 0, else settling_time() \f$4 H / c\f$.
  double ramp_time(const Parameters &prm);

  /**
   * Steps between two rows of curve.csv: `Output/Curve interval` if > 0,
   * else \f$\max(1, \mathrm{round}(\varepsilon_p H / 400 / (\dot u \Delta
   * t)))\f$, a row every \f$\varepsilon_p H / 400\f$ of displacement (about
   * 2000 rows to a peak at five times the first-damage strain), with
   * @p eps_p \f$\varepsilon_p\f$ the mean critical strain [-], @p rate
   * \f$\dot u\f$ the grip's rate [m/s] and @p time_step \f$\Delta t\f$ [s].
   */
  std::size_t curve_interval(const Parameters &prm,
                             const double      eps_p,
                             const double      rate,
                             const double      time_step);

  /**
   * The grip displacement [m] at which a run stops: `Loading/Final
   * displacement` if > 0, else the safety stop of a run to failure that
   * never fails, twice the displacement at which every bar of the height
   * would be broken: \f$2 \varepsilon_p (\varepsilon_r / \varepsilon_p)
   * H\f$ with the ratio constitutive::limit_strain_ratio() of
   * `Material/Characteristic length`, the lattice's area coefficient
   * @p phi [-] and `Lattice/Module size`; @p eps_p \f$\varepsilon_p\f$ the
   * mean critical strain [-].
   */
  double displacement_limit(const Parameters &prm,
                            const double      eps_p,
                            const double      phi);
} // namespace ldemfem

#endif
