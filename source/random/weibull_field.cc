#include <ldemfem/random/weibull_field.h>

#include <Random123/philox.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace ldemfem
{
  namespace random
  {
    namespace
    {
      /// Riemann zeta(n) for n = 2 .. 20 (computed with mpmath, 30 digits).
      constexpr double zeta_values[] = {1.6449340668482264365,
                                        1.2020569031595942854,
                                        1.0823232337111381915,
                                        1.0369277551433699263,
                                        1.0173430619844491397,
                                        1.0083492773819228268,
                                        1.0040773561979443394,
                                        1.0020083928260822144,
                                        1.0009945751278180853,
                                        1.0004941886041194646,
                                        1.0002460865533080483,
                                        1.0001227133475784891,
                                        1.0000612481350587048,
                                        1.0000305882363070205,
                                        1.0000152822594086519,
                                        1.0000076371976378998,
                                        1.0000038172932649998,
                                        1.0000019082127165539,
                                        1.0000009539620338728};

      /// Below this x = 1/k (that is for k > 20) the series is used.
      constexpr double series_limit = 0.05;

      /**
       * \f$h(x) = g(x)/x^2\f$ with
       * \f$g(x) = \ln\Gamma(1+2x) - 2\ln\Gamma(1+x) = \ln(1+CV^2)\f$,
       * from \f$\ln\Gamma(1+z) = -\gamma z +
       * \sum_{n\ge2}(-1)^n\zeta(n)z^n/n\f$: \f$h(x) =
       * \sum_{n\ge2}(-1)^n\zeta(n)(2^n-2)x^{n-2}/n\f$. The linear terms cancel
       * exactly, which the difference of two std::lgamma calls cannot do once x
       * is small. Valid (to round-off) for x <= 0.05.
       */
      double
      h_series(const double x)
      {
        double sum   = 0.0;
        double x_pow = 1.0; // x^(n-2)
        double two_n = 4.0; // 2^n
        double sign  = 1.0; // (-1)^n
        for (unsigned int n = 2; n <= 20; ++n)
        {
          sum += sign * zeta_values[n - 2] * (two_n - 2.0) / n * x_pow;
          x_pow *= x;
          two_n *= 2.0;
          sign = -sign;
        }
        return sum;
      }

      /**
       * \f$\ln\sqrt{g(x)}\f$ for \f$x = 1/k = e^{-t}\f$, given t = ln k. Works
       * for any k > 0 up to and beyond the overflow of k itself, since in the
       * series branch \f$\ln\sqrt g = -t + \ln\sqrt{h(x)}\f$.
       */
      double
      log_sqrt_g(const double t)
      {
        const double x = std::exp(-t);
        if (x <= series_limit)
          return -t + 0.5 * std::log(h_series(x));
        return 0.5
               * std::log(std::lgamma(1.0 + 2.0 * x)
                          - 2.0 * std::lgamma(1.0 + x));
      }

      /// \f$\ln\sqrt{\ln(1+CV^2)}\f$, without underflow for tiny CV.
      double
      log_sqrt_log1p_cv2(const double cv)
      {
        if (cv < 1e-100)
          return std::log(cv); // ln(1 + cv^2) = cv^2 to round-off
        const double cv2 = cv * cv;
        return std::log(cv) + 0.5 * std::log(std::log1p(cv2) / cv2);
      }

      /**
       * The Weibull shape k for a coefficient of variation 0 < @p cv <= 2:
       * bisection on t = ln k of \f$\phi(t) = \ln\sqrt{g(e^{-t})} -
       * \ln\sqrt{\ln(1+CV^2)}\f$, which decreases monotonically in t. The
       * bracket starts at k = 1/4 (CV = 8.3) and at twice the small-CV
       * asymptote \f$k \approx \pi/(\sqrt6\,CV)\f$, widened if ever needed.
       */
      double
      shape_from_cv(const double cv)
      {
        const double target = log_sqrt_log1p_cv2(cv);
        const auto   phi
          = [target](const double t) { return log_sqrt_g(t) - target; };

        double t_lo = std::log(0.25);
        double t_hi = std::log(2.0 * std::sqrt(zeta_values[0]) + 2.0) - target;
        while (phi(t_lo) <= 0.0)
          t_lo -= 1.0;
        while (phi(t_hi) >= 0.0)
          t_hi += 1.0;

        for (unsigned int i = 0; i < 400; ++i)
        {
          const double t_mid = 0.5 * (t_lo + t_hi);
          if (!(t_mid > t_lo && t_mid < t_hi))
            break; // the bracket is as narrow as doubles allow
          const double f = phi(t_mid);
          if (f == 0.0)
            return std::exp(t_mid);
          if (f > 0.0)
            t_lo = t_mid;
          else
            t_hi = t_mid;
        }
        return std::exp(0.5 * (t_lo + t_hi));
      }

      /// True for the degenerate (CV = 0) distribution.
      bool
      is_degenerate(const WeibullDistribution &d)
      {
        return std::isinf(d.shape);
      }
    } // namespace

    WeibullDistribution
    WeibullDistribution::from_mean_cv(const double mean, const double cv)
    {
      if (!(std::isfinite(mean) && mean > 0.0))
        throw std::invalid_argument(
          "The mean of a Weibull distribution must be positive and finite, "
          "got "
          + std::to_string(mean));
      if (!(std::isfinite(cv) && cv >= 0.0 && cv <= 2.0))
        throw std::invalid_argument(
          "The coefficient of variation of a Weibull distribution must lie "
          "in [0, 2], got "
          + std::to_string(cv));

      WeibullDistribution d;
      d.degenerate_mean = mean;
      if (cv == 0.0)
      {
        d.shape = std::numeric_limits<double>::infinity();
        d.scale = mean;
        return d;
      }
      d.shape = shape_from_cv(cv);
      // For CV below about 1e-308 k overflows to infinity: the distribution
      // is then degenerate and the scale is the mean.
      d.scale
        = std::isinf(d.shape) ? mean : mean / std::tgamma(1.0 + 1.0 / d.shape);
      return d;
    }

    double
    WeibullDistribution::quantile(const double u) const
    {
      if (is_degenerate(*this))
        return degenerate_mean;
      // -log(1 - u) through log1p keeps the small quantiles accurate; u = 0
      // gives 0, u = 1 infinity, u outside [0, 1] NaN.
      return scale * std::pow(-std::log1p(-u), 1.0 / shape);
    }

    double
    WeibullDistribution::mean() const
    {
      if (is_degenerate(*this))
        return degenerate_mean;
      return scale * std::tgamma(1.0 + 1.0 / shape);
    }

    double
    WeibullDistribution::cv() const
    {
      if (is_degenerate(*this))
        return 0.0;
      // CV^2 = exp(g) - 1 with g = ln(1 + CV^2); for tiny g, CV = sqrt(g).
      const double lsg = log_sqrt_g(std::log(shape));
      const double g   = std::exp(2.0 * lsg);
      if (g < 1e-20)
        return std::exp(lsg) * (1.0 + 0.25 * g);
      return std::sqrt(std::expm1(g));
    }

    double
    uniform_open01(const std::uint64_t seed,
                   const std::uint64_t id,
                   const std::uint32_t stream)
    {
      using Philox                   = r123::Philox4x32_R<10>;
      const Philox::key_type key     = {{static_cast<std::uint32_t>(seed),
                                         static_cast<std::uint32_t>(seed >> 32)}};
      const Philox::ctr_type counter = {{static_cast<std::uint32_t>(id),
                                         static_cast<std::uint32_t>(id >> 32),
                                         stream,
                                         0u}};
      const Philox::ctr_type out     = Philox()(counter, key);
      const std::uint64_t    bits
        = (static_cast<std::uint64_t>(out[0]) << 32) | out[1];
      // The top 52 bits, centred in their cell: ((j + 1/2) / 2^52) lies in
      // [2^-53, 1 - 2^-53] and every step of the conversion is exact. (With
      // 53 bits, j + 1/2 is not representable for j >= 2^52 and the largest
      // j rounds to exactly 1.)
      constexpr double two_to_minus_52 = 1.0 / 4503599627370496.0;
      return (static_cast<double>(bits >> 12) + 0.5) * two_to_minus_52;
    }

    void
    sample_field(const WeibullDistribution &distribution,
                 const std::uint64_t        seed,
                 const std::uint64_t        first_id,
                 const std::size_t          n,
                 double                    *values)
    {
      if (n > 0 && values == nullptr)
        throw std::invalid_argument("sample_field: values is a null pointer");
      for (std::size_t i = 0; i < n; ++i)
        values[i]
          = distribution.quantile(uniform_open01(seed, first_id + i, 0));
    }

    SampleStatistics
    sample_statistics(const double *values, const std::size_t n)
    {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      if (n == 0)
        return {nan, nan};
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        sum += values[i];
      const double mean = sum / n;
      if (n == 1)
        return {mean, nan};
      // Two passes, with the corrected sum of squares (Chan, Golub, LeVeque).
      double sum_d = 0.0, sum_d2 = 0.0;
      for (std::size_t i = 0; i < n; ++i)
      {
        const double d = values[i] - mean;
        sum_d += d;
        sum_d2 += d * d;
      }
      const double variance = (sum_d2 - sum_d * sum_d / n) / (n - 1);
      return {mean, std::sqrt(variance > 0.0 ? variance : 0.0) / mean};
    }
  } // namespace random
} // namespace ldemfem
