#ifndef ldemfem_core_coupling_band_h
#define ldemfem_core_coupling_band_h

/**
 * @file
 * The hybrid's lattice band and overlap (`Coupling/Lattice height`,
 * `Coupling/Overlap width`), as given or, where 0, chosen for the size
 * (doc/hybrid.md section 11). No deal.II.
 */

#include <string>

namespace ldemfem
{
  struct Parameters;

  /// What choose_coupling_band() decided.
  struct CouplingBand
  {
    /// false: the whole specimen is lattice (the automatic band would have
    /// been more than half of its height, see choose_coupling_band()).
    bool hybrid = true;
    /// Whether the band and the overlap were chosen here (`Lattice height`
    /// = 0, `Overlap width` = 0) rather than given.
    bool automatic_band = false, automatic_overlap = false;
    /// The specimen's height, the band's and the overlap's, in modules.
    long height_modules = 0, band_modules = 0, overlap_modules = 0;
    /// The band's height and the overlap's width [m] (#band_modules and
    /// #overlap_modules times the module size).
    double lattice_height = 0.0, overlap_width = 0.0;
    /// Why, in one sentence (the console line and summary.json's
    /// `model.coupling.reason`).
    std::string reason;
  };

  /// The automatic band's share of the specimen's height [-]: the band of
  /// the evidence (doc/hybrid.md sections 10, 11).
  constexpr double automatic_band_fraction = 0.2;
  /// The automatic overlap [modules]: the evidence's.
  constexpr long automatic_overlap_modules = 2;
  /// The least breakable part of an automatic band (the band minus its two
  /// overlaps) [modules]: the crack zone must fit; the thinnest breakable
  /// part of the evidence (b = 0.5 m, band 0.2 b = 20 modules, overlaps of
  /// 2).
  constexpr long minimum_breakable_modules = 16;

  /// The hybrid warns when its far field's largest principal strain at the
  /// peak passes this fraction of the lattice's mean first-damage strain
  /// \f$\bar\varepsilon_p = \sqrt{\mu(G_f) / (d_{eq} E)}\f$
  /// (`Coupling/Far field law = elastic`) [-] (doc/hybrid.md section 11).
  constexpr double far_field_warning_fraction_elastic = 0.5;
  /// ... or this fraction of the calibrated damage law's last strain, the
  /// calibration's peak (`Coupling/Far field law = damage`) [-].
  constexpr double far_field_warning_fraction_damage = 1.1;

  /**
   * The band and overlap of a hybrid on a specimen @p height_modules
   * modules of @p module_size [m] high, from the requested band
   * @p band_modules and overlap @p overlap_modules (0: automatic).
   *
   * The overlap: the requested one, or #automatic_overlap_modules (w = 2).
   * The band: the requested one (checked by coupling::HybridGeometry), or
   * \f[
   *   n_h = \max\left(\lceil 0.2\, n_H \rceil,\; 2 n_w + 16\right),
   * \f]
   * plus one if \f$n_H - n_h\f$ is odd (the band is centred on whole
   * modules), with \f$n_H\f$ the specimen's height in modules,
   * #automatic_band_fraction and #minimum_breakable_modules. If that
   * automatic band is more than half of the height (\f$2 n_h > n_H\f$, for
   * w = 2 below 40 modules, b < 0.2 m with modules of 5 mm) the specimen
   * is taken whole as lattice (#hybrid false): the far fields would save
   * less than half of the lattice, while the damage law's calibration
   * alone runs a lattice of 40 x 40 modules.
   */
  CouplingBand choose_coupling_band(const long   height_modules,
                                    const double module_size,
                                    const long   band_modules,
                                    const long   overlap_modules);

  /**
   * choose_coupling_band() for @p prm: `Specimen/Height`,
   * `Lattice/Module size`, `Coupling/Lattice height` and `Coupling/Overlap
   * width`, each rounded to whole modules (coupling::HybridGeometry::from()
   * refuses a given length that is not).
   */
  CouplingBand coupling_band(const Parameters &prm);
} // namespace ldemfem

#endif
