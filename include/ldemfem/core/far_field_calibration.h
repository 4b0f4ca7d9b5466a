#ifndef ldemfem_core_far_field_calibration_h
#define ldemfem_core_far_field_calibration_h

#include <ldemfem/constitutive/damage_curve.h>
#include <ldemfem/core/parameters.h>

#include <mpi.h>

#include <string>
#include <vector>

/**
 * @file
 * The far field's damage law computed from the lattice itself
 * (doc/hybrid.md §10): a full-lattice specimen of the same material and
 * module size, pulled between frictionless platens, whose bulk
 * stress-strain response up to its peak gives \f$d(\kappa)\f$.
 */

namespace ldemfem
{
  /// The samples of a calibration run and the curve they give.
  struct FarFieldCalibration
  {
    /// The calibration specimen's size b [m] (a square b x b x L).
    double size = 0.0;
    /// Per sample, in order of time, to the first sample past the peak:
    /// the gauge strain [-] (the mean y-displacement of the nodes at
    /// \f$y_2 \approx 3b/4\f$ minus that of the nodes at \f$y_1 \approx
    /// b/4\f$, over \f$y_2 - y_1\f$), the stress at the lower support
    /// [Pa], and the bars damaged or broken.
    std::vector<double>      strain, stress;
    std::vector<std::size_t> damaged_bars;
    /// The sample of the peak stress.
    std::size_t peak_sample = 0;
    /// \f$E_0\f$ [Pa]: the far field's own modulus in the calibration's
    /// uniaxial stress (the lattice's cubic tensor, \f$\sigma_{xx} = 0\f$,
    /// plane strain or \f$\sigma_{zz} = 0\f$), which the damage
    /// multiplies: d makes the far field's secant the lattice's.
    double initial_modulus = 0.0;
    /// The gauge's measured modulus [Pa], a check of \f$E_0\f$: the
    /// least-squares slope through the origin, \f$\sum \sigma
    /// \varepsilon / \sum \varepsilon^2\f$, of the samples before the
    /// first damaged bar whose strain is at least a tenth of the last such
    /// sample's (a little below \f$E_0\f$ while the loading ramps up: the
    /// support's stress lags the gauge's strain).
    double gauge_modulus = 0.0;
    /// constitutive::DamageCurve::from_secant() with \f$E_0\f$ of the
    /// samples from the last one before the first damaged bar (d = 0 there:
    /// the lattice is elastic) to the peak.
    constitutive::DamageCurve curve;
  };

  /**
   * Run the calibration specimen of @p prm on the ranks of @p communicator
   * (the same on any number of them): @p prm's material, lattice, time
   * integration and seed, a tenth of its loading rate (the support's
   * stress then follows the gauge's strain without the ringing of the
   * ramp, doc/hybrid.md §10), a square prism of
   * `Coupling/Calibration size` between frictionless platens
   * (`Grips/Lateral restraint = false`, fixed, with @p prm's platen links),
   * loaded at the constant rate, no hybrid; a sample every (mean
   * \f$\varepsilon_p\f$ b / 400) of grip displacement, as curve.csv's rows;
   * until the stress has fallen below 0.95 of its peak with a bar broken.
   * Throws std::runtime_error if no elastic sample was taken before the
   * first damage or the run never peaked. Collective.
   */
  FarFieldCalibration calibrate_far_field(const Parameters &prm,
                                          MPI_Comm          communicator);

  /**
   * Write @p calibration into @p directory: far-field-law.csv (the curve:
   * `strain,damage`, readable by `Coupling/Damage curve`) and
   * far-field-calibration.csv (every sample: `strain,stress_pa,
   * damaged_bars,secant_damage`, the last column \f$1 - \sigma / (E_0
   * \varepsilon)\f$ before the running maximum). Full precision, so the
   * curve read back is the curve written.
   */
  void write_far_field_calibration(const FarFieldCalibration &calibration,
                                   const std::string         &directory);
} // namespace ldemfem

#endif
