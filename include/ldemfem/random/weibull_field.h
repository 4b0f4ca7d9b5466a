#ifndef ldemfem_random_weibull_field_h
#define ldemfem_random_weibull_field_h

#include <cstddef>
#include <cstdint>

namespace ldemfem
{
  namespace random
  {
    /**
     * A two-parameter Weibull distribution,
     * \f$F(x) = 1 - \exp(-(x/\lambda)^k)\f$, with mean
     * \f$\lambda\Gamma(1+1/k)\f$ and
     * \f$CV^2 + 1 = \Gamma(1+2/k)/\Gamma(1+1/k)^2\f$.
     */
    struct WeibullDistribution
    {
      /// Shape k [-]; infinite for CV = 0 (every value equals the mean).
      double shape;
      /// Scale \f$\lambda\f$ [units of the variable].
      double scale;
      /// The mean of a degenerate (CV = 0) distribution.
      double degenerate_mean;

      /// Solve for k and \f$\lambda\f$ from @p mean > 0 and 0 <= @p cv <= 2.
      /// Throws std::invalid_argument otherwise.
      static WeibullDistribution from_mean_cv(const double mean,
                                              const double cv);

      /// The value of quantile @p u in (0, 1).
      double quantile(const double u) const;

      /// Mean of the distribution.
      double mean() const;

      /// Coefficient of variation.
      double cv() const;
    };

    /**
     * A uniform number in (0, 1), exclusive at both ends, that depends only on
     * (@p seed, @p id, @p stream): Philox4x32-10 from Random123 keyed by the
     * seed, counter (id, stream). The same triple gives the same number
     * whatever the number of ranks or threads.
     */
    double uniform_open01(const std::uint64_t seed,
                          const std::uint64_t id,
                          const std::uint32_t stream = 0);

    /**
     * Fill @p values[i] for global ids first_id .. first_id + n - 1 with
     * independent draws of @p distribution (stream 0).
     */
    void sample_field(const WeibullDistribution &distribution,
                      const std::uint64_t        seed,
                      const std::uint64_t        first_id,
                      const std::size_t          n,
                      double                    *values);

    /// Sample mean and coefficient of variation of @p n values.
    struct SampleStatistics
    {
      double mean;
      double cv;
    };

    /// Mean and CV (with the n-1 variance) of @p values.
    SampleStatistics sample_statistics(const double     *values,
                                       const std::size_t n);
  } // namespace random
} // namespace ldemfem

#endif
