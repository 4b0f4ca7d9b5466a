#ifndef ldemfem_constitutive_damage_curve_h
#define ldemfem_constitutive_damage_curve_h

#include <string>
#include <vector>

namespace ldemfem
{
  namespace constitutive
  {
    /**
     * The isotropic damage law of the far field (doc/hybrid.md §10):
     * \f$\sigma = (1 - d(\kappa))\, C \varepsilon\f$, with \f$\kappa\f$
     * the largest equivalent strain a point has reached and \f$d\f$ this
     * curve, piecewise linear through the points \f$(\kappa_i, d_i)\f$:
     * \f$d = 0\f$ up to \f$\kappa_0\f$, and \f$d = d_n\f$ beyond the last
     * point, whose strain is the calibration's peak: past it the far field
     * keeps its damage and never softens (localisation belongs to the
     * lattice band). Strains are strictly increasing and non-negative,
     * damages non-decreasing in [0, 1). An empty curve is the elastic far
     * field (\f$d = 0\f$).
     */
    class DamageCurve
    {
    public:
      /// The elastic law: no point, d = 0.
      DamageCurve() = default;

      /// The curve through @p strain [-] and @p damage [-]; throws
      /// std::invalid_argument naming what is wrong (sizes differ, fewer
      /// than 2 points, the first damage not 0, a strain not above the one
      /// before or negative, a damage outside [0, 1) or below the one
      /// before).
      DamageCurve(std::vector<double> strain, std::vector<double> damage);

      /**
       * The secant damage of a measured bulk response: samples of the
       * strain @p strain [-] and the stress @p stress [Pa] of a uniaxial
       * test in order of time, up to its peak, and the modulus
       * @p initial_modulus [Pa] of its elastic part. Each sample gives
       * \f$1 - \sigma / (E_0 \varepsilon)\f$ clipped to [0, 1); the
       * curve takes the largest of those reached so far (damage does not
       * heal, and the running largest keeps d monotone where the measured
       * stress scatters) at the samples whose strain exceeds every strain
       * before (the others carry no new state), from \f$(0, 0)\f$.
       * Throws std::invalid_argument if fewer than two points result or
       * @p initial_modulus is not positive.
       */
      static DamageCurve from_secant(const std::vector<double> &strain,
                                     const std::vector<double> &stress,
                                     const double initial_modulus);

      /// Read the columns `strain` and `damage` of the CSV file @p file
      /// (a header row, then numbers; other columns ignored); throws
      /// std::runtime_error naming the file and what is wrong.
      static DamageCurve read_csv(const std::string &file);

      /// Whether this is the elastic law (no points).
      bool
      empty() const
      {
        return kappa.empty();
      }

      /// \f$d(\kappa)\f$ [-] at equivalent strain @p equivalent_strain.
      double damage(const double equivalent_strain) const;

      /// The strains \f$\kappa_i\f$ [-] of the points.
      const std::vector<double> &
      strains() const
      {
        return kappa;
      }

      /// The damages \f$d_i\f$ [-] of the points.
      const std::vector<double> &
      damages() const
      {
        return d;
      }

    private:
      std::vector<double> kappa, d;
    };
  } // namespace constitutive
} // namespace ldemfem

#endif
