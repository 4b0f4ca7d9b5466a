#include <ldemfem/random/correlated_field.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ldemfem
{
  namespace random
  {
    namespace
    {
      /// Philox streams of the two uniforms of the Box-Muller transform
      /// (stream 0 is the independent per-bar field of sample_field()).
      constexpr std::uint32_t stream_radius = 1;
      constexpr std::uint32_t stream_angle  = 2;

      /// Noise points per correlation length: h = ell / 4, where the
      /// Poisson-summation ripple of the covariance is 2 exp(-4 pi^2).
      constexpr double points_per_correlation_length = 4.0;

      /// Kernel support in correlation lengths: |x - a h| <= 4 ell. The
      /// terms left out change a covariance by at most about
      /// exp(-2 (4 + 1/4)^2) = 2e-16 of its largest term.
      constexpr double support_in_correlation_lengths = 4.0;

      /// Grid index offset in a noise id and the bits per axis: an id is
      /// (i + 2^20) | (j + 2^20) << 21 | (k + 2^20) << 42, where i is the
      /// index of a Box-Muller pair along x (noise points 2i and 2i + 1).
      constexpr long long    id_offset = 1LL << 20;
      constexpr unsigned int id_bits   = 21;

      /// The id of the noise at integer grid coordinates (i, j, k).
      std::uint64_t
      noise_id(const long long i, const long long j, const long long k)
      {
        return static_cast<std::uint64_t>(i + id_offset)
               | (static_cast<std::uint64_t>(j + id_offset) << id_bits)
               | (static_cast<std::uint64_t>(k + id_offset) << (2 * id_bits));
      }

      /**
       * Two independent standard normal numbers for (@p seed, @p id) by
       * Box-Muller: \f$r\cos\theta\f$ and \f$r\sin\theta\f$ with
       * \f$r = \sqrt{-2\ln u_1}\f$, \f$\theta = 2\pi u_2\f$.
       */
      std::array<double, 2>
      standard_normal_pair(const std::uint64_t seed, const std::uint64_t id)
      {
        const double u1    = uniform_open01(seed, id, stream_radius);
        const double u2    = uniform_open01(seed, id, stream_angle);
        const double r     = std::sqrt(-2.0 * std::log(u1));
        const double theta = 2.0 * M_PI * u2;
        return {{r * std::cos(theta), r * std::sin(theta)}};
      }

      /// The largest integer not above a / 2.
      long long
      floor_half(const long long a)
      {
        return a >= 0 ? a / 2 : -((1 - a) / 2);
      }

      int
      max_threads()
      {
#ifdef _OPENMP
        return omp_get_max_threads();
#else
        return 1;
#endif
      }
    } // namespace

    double
    GaussianRandomField::AxisKernel::covariance(const std::size_t m,
                                                const std::size_t n) const
    {
      const long long lo  = std::max(start[m], start[n]);
      const long long hi  = std::min(start[m] + (long long)count[m],
                                    start[n] + (long long)count[n]);
      double          sum = 0.0;
      for (long long a = lo; a < hi; ++a)
        sum += weight[m * max_taps + (a - start[m])]
               * weight[n * max_taps + (a - start[n])];
      return sum;
    }

    GaussianRandomField::GaussianRandomField(
      const std::uint64_t          seed,
      const double                 correlation_length,
      const std::array<double, 3> &box_min,
      const std::array<double, 3> &box_max,
      const std::array<bool, 3>   &varies_along,
      const double                 evaluation_spacing)
      : origin(box_min)
      , ell(correlation_length)
      , h(correlation_length / points_per_correlation_length)
      , e(evaluation_spacing > 0.0 ? evaluation_spacing : h)
    {
      if (!(std::isfinite(correlation_length) && correlation_length > 0.0))
        throw std::invalid_argument(
          "GaussianRandomField: the correlation length must be positive and "
          "finite, got "
          + std::to_string(correlation_length) + " m");
      if (!(std::isfinite(evaluation_spacing) && evaluation_spacing >= 0.0))
        throw std::invalid_argument(
          "GaussianRandomField: the evaluation spacing must be positive (or "
          "0 for a quarter of the correlation length), got "
          + std::to_string(evaluation_spacing) + " m");
      for (unsigned int d = 0; d < 3; ++d)
      {
        const double extent = box_max[d] - box_min[d];
        if (!(std::isfinite(box_min[d]) && std::isfinite(box_max[d])
              && extent >= 0.0))
          throw std::invalid_argument(
            "GaussianRandomField: the box must have finite corners with "
            "box_min <= box_max, got ["
            + std::to_string(box_min[d]) + ", " + std::to_string(box_max[d])
            + "] m along axis " + std::to_string(d));
        build_axis(d, varies_along[d], extent);
      }
      generate(seed);
    }

    void
    GaussianRandomField::build_axis(const unsigned int axis,
                                    const bool         varies,
                                    const double       extent)
    {
      AxisKernel &k = axes[axis];
      k             = AxisKernel();
      if (!varies)
      {
        k.start  = {0};
        k.count  = {1};
        k.weight = {1.0};
        return;
      }
      const double cells
        = extent > 0.0 ? std::ceil(extent / e * (1.0 - 1e-12)) : 0.0;
      if (!(cells < double(id_offset)))
        throw std::invalid_argument(
          "GaussianRandomField: more than 2^20 evaluation nodes along axis "
          + std::to_string(axis) + " (extent " + std::to_string(extent)
          + " m, spacing " + std::to_string(e) + " m)");
      k.n_nodes = static_cast<std::size_t>(cells) + 1;

      const double radius = support_in_correlation_lengths * ell;
      k.start.resize(k.n_nodes);
      k.count.resize(k.n_nodes);
      for (std::size_t v = 0; v < k.n_nodes; ++v)
      {
        const double    x = v * e;
        const long long lo
          = static_cast<long long>(std::ceil((x - radius) / h));
        const long long hi
          = static_cast<long long>(std::floor((x + radius) / h));
        k.start[v] = lo;
        k.count[v] = static_cast<unsigned>(hi - lo + 1);
        k.max_taps = std::max<std::size_t>(k.max_taps, k.count[v]);
      }
      k.min_noise                = k.start.front();
      const long long last_noise = k.start.back() + k.count.back() - 1;
      k.n_noise                  = last_noise - k.min_noise + 1;
      if (k.min_noise + id_offset < 0
          || last_noise + id_offset >= (1LL << id_bits))
        throw std::invalid_argument(
          "GaussianRandomField: more than 2^20 noise points along axis "
          + std::to_string(axis) + " (extent " + std::to_string(extent)
          + " m, correlation length " + std::to_string(ell) + " m)");

      // k_v(a) = exp(-2 (x_v - a h)^2 / ell^2), scaled to unit sum of squares.
      k.weight.assign(k.n_nodes * k.max_taps, 0.0);
      for (std::size_t v = 0; v < k.n_nodes; ++v)
      {
        double *w           = &k.weight[v * k.max_taps];
        double  sum_squares = 0.0;
        for (unsigned t = 0; t < k.count[v]; ++t)
        {
          const double s = (v * e - (k.start[v] + (long long)t) * h) / ell;
          w[t]           = std::exp(-2.0 * s * s);
          sum_squares += w[t] * w[t];
        }
        const double scale = 1.0 / std::sqrt(sum_squares);
        for (unsigned t = 0; t < k.count[v]; ++t)
          w[t] *= scale;
      }
      k.next_covariance.resize(k.n_nodes - 1);
      for (std::size_t v = 0; v + 1 < k.n_nodes; ++v)
        k.next_covariance[v] = k.covariance(v, v + 1);
    }

    void
    GaussianRandomField::generate(const std::uint64_t seed)
    {
      const AxisKernel &X = axes[0], &Y = axes[1], &Z = axes[2];
      const std::size_t nx = X.n_nodes, ny = Y.n_nodes, nz = Z.n_nodes;
      node_values.assign(nx * ny * nz, 0.0);
      // With a single noise layer feeding a single node layer (z does not
      // vary), the rows accumulate straight into the node values.
      const bool one_layer = Z.n_noise == 1 && nz == 1;

      // Blocks of rows j of the evaluation grid: each block draws the noise
      // rows it needs and owns its rows of every layer. Every node sums the
      // noise in the same order (x, then rows b increasing, then layers c
      // increasing) whatever the blocks, so the result does not depend on
      // the number of threads.
      const long long n_blocks
        = std::max<long long>(1, std::min<long long>(max_threads(), ny));
#pragma omp parallel for schedule(static, 1)
      for (long long block = 0; block < n_blocks; ++block)
      {
        const std::size_t j0 = block * ny / n_blocks;
        const std::size_t j1 = (block + 1) * ny / n_blocks;
        if (j0 == j1)
          continue;
        long long b_lo = Y.start[j0], b_hi = Y.start[j0] + Y.count[j0];
        for (std::size_t j = j0; j < j1; ++j)
        {
          b_lo = std::min(b_lo, Y.start[j]);
          b_hi = std::max(b_hi, Y.start[j] + (long long)Y.count[j]);
        }
        std::vector<double> noise(X.n_noise), x_row(nx),
          layer(one_layer ? 0 : (j1 - j0) * nx);
        for (long long c = Z.min_noise; c < Z.min_noise + (long long)Z.n_noise;
             ++c)
        {
          double *rows = one_layer ? &node_values[j0 * nx] : layer.data();
          std::fill(rows, rows + (j1 - j0) * nx, 0.0);
          std::size_t j_first = j0;
          for (long long b = b_lo; b < b_hi; ++b)
          {
            // Noise points 2p and 2p + 1 of a row share the draw of id
            // (p, b, c): the cosine and the sine of one Box-Muller pair.
            const long long a_end = X.min_noise + (long long)X.n_noise;
            for (long long pair = floor_half(X.min_noise); 2 * pair < a_end;
                 ++pair)
            {
              const std::array<double, 2> xi
                = standard_normal_pair(seed, noise_id(pair, b, c));
              for (unsigned int q = 0; q < 2; ++q)
              {
                const long long a = 2 * pair + q;
                if (a >= X.min_noise && a < a_end)
                  noise[a - X.min_noise] = xi[q];
              }
            }
            for (std::size_t i = 0; i < nx; ++i)
            {
              const double  *w   = &X.weight[i * X.max_taps];
              const double  *xi  = &noise[X.start[i] - X.min_noise];
              double         s   = 0.0;
              const unsigned n_t = X.count[i];
              for (unsigned t = 0; t < n_t; ++t)
                s += w[t] * xi[t];
              x_row[i] = s;
            }
            while (j_first < j1
                   && Y.start[j_first] + (long long)Y.count[j_first] <= b)
              ++j_first;
            for (std::size_t j = j_first; j < j1 && Y.start[j] <= b; ++j)
            {
              if (b >= Y.start[j] + (long long)Y.count[j])
                continue;
              const double w   = Y.weight[j * Y.max_taps + (b - Y.start[j])];
              double      *row = rows + (j - j0) * nx;
              for (std::size_t i = 0; i < nx; ++i)
                row[i] += w * x_row[i];
            }
          }
          if (one_layer)
            continue;
          for (std::size_t k = 0; k < nz; ++k)
          {
            if (c < Z.start[k] || c >= Z.start[k] + (long long)Z.count[k])
              continue;
            const double w   = Z.weight[k * Z.max_taps + (c - Z.start[k])];
            double      *out = &node_values[(k * ny + j0) * nx];
            for (std::size_t n = 0; n < layer.size(); ++n)
              out[n] += w * layer[n];
          }
        }
      }
    }

    double
    GaussianRandomField::target_correlation(const double r,
                                            const double correlation_length)
    {
      const double x = r / correlation_length;
      return std::exp(-x * x);
    }

    void
    GaussianRandomField::locate(const std::array<double, 3> &p,
                                const unsigned int           axis,
                                std::size_t                 &cell,
                                double                      &t) const
    {
      cell                = 0;
      t                   = 0.0;
      const std::size_t n = axes[axis].n_nodes;
      if (n < 2)
        return;
      const double last = double(n - 1);
      double       s    = (p[axis] - origin[axis]) / e;
      const double tol  = 1e-9 * last;
      if (!(s >= -tol && s <= last + tol))
        throw std::invalid_argument("GaussianRandomField: point coordinate "
                                    + std::to_string(p[axis]) + " m along axis "
                                    + std::to_string(axis)
                                    + " lies outside the box of the field");
      s = std::min(std::max(s, 0.0), last);
      // Round to a node when within round-off of it, so that a point meant
      // to be a node gets the node's value exactly.
      const double nearest = std::round(s);
      if (std::fabs(s - nearest) < 1e-9)
        s = nearest;
      cell = std::min(static_cast<std::size_t>(s), n - 2);
      t    = s - double(cell);
    }

    double
    GaussianRandomField::value(const std::array<double, 3> &p) const
    {
      std::size_t  cell[3];
      double       t[3];
      unsigned int n_corner[3];
      double       variance = 1.0;
      for (unsigned int d = 0; d < 3; ++d)
      {
        locate(p, d, cell[d], t[d]);
        n_corner[d] = axes[d].n_nodes > 1 ? 2 : 1;
        if (n_corner[d] == 2 && t[d] > 0.0)
          variance
            *= (1.0 - t[d]) * (1.0 - t[d]) + t[d] * t[d]
               + 2.0 * t[d] * (1.0 - t[d]) * axes[d].next_covariance[cell[d]];
      }
      const std::size_t nx = axes[0].n_nodes, ny = axes[1].n_nodes;
      double            sum = 0.0;
      for (unsigned int c = 0; c < n_corner[2]; ++c)
        for (unsigned int b = 0; b < n_corner[1]; ++b)
          for (unsigned int a = 0; a < n_corner[0]; ++a)
          {
            const double w = (a ? t[0] : 1.0 - t[0]) * (b ? t[1] : 1.0 - t[1])
                             * (c ? t[2] : 1.0 - t[2]);
            if (w == 0.0)
              continue;
            sum += w
                   * node_values[((cell[2] + c) * ny + cell[1] + b) * nx
                                 + cell[0] + a];
          }
      return variance == 1.0 ? sum : sum / std::sqrt(variance);
    }

    void
    GaussianRandomField::evaluate(const double     *points,
                                  const std::size_t n_points,
                                  double           *g) const
    {
      if (n_points > 0 && (points == nullptr || g == nullptr))
        throw std::invalid_argument(
          "GaussianRandomField::evaluate: null pointer");
      const long long n = n_points;
#pragma omp parallel for schedule(static)
      for (long long i = 0; i < n; ++i)
        g[i] = value({{points[3 * i], points[3 * i + 1], points[3 * i + 2]}});
    }

    double
    GaussianRandomField::correlation(const std::array<double, 3> &p,
                                     const std::array<double, 3> &q) const
    {
      double rho = 1.0;
      for (unsigned int d = 0; d < 3; ++d)
      {
        const AxisKernel &k = axes[d];
        std::size_t       cp, cq;
        double            tp, tq;
        locate(p, d, cp, tp);
        locate(q, d, cq, tq);
        if (k.n_nodes < 2)
          continue; // a single node: the same value along this axis
        const double np[2] = {1.0 - tp, tp}, nq[2] = {1.0 - tq, tq};
        double       num = 0.0, var_p = 0.0, var_q = 0.0;
        for (unsigned int a = 0; a < 2; ++a)
          for (unsigned int b = 0; b < 2; ++b)
          {
            num += np[a] * nq[b] * k.covariance(cp + a, cq + b);
            var_p += np[a] * np[b] * k.covariance(cp + a, cp + b);
            var_q += nq[a] * nq[b] * k.covariance(cq + a, cq + b);
          }
        rho *= num / std::sqrt(var_p * var_q);
      }
      return rho;
    }

    std::size_t
    GaussianRandomField::memory_consumption() const
    {
      std::size_t bytes
        = sizeof(*this) + sizeof(double) * node_values.capacity();
      for (const AxisKernel &k : axes)
        bytes += sizeof(long long) * k.start.capacity()
                 + sizeof(unsigned) * k.count.capacity()
                 + sizeof(double)
                     * (k.weight.capacity() + k.next_covariance.capacity());
      return bytes;
    }

    double
    standard_normal_cdf(const double g)
    {
      constexpr double largest_below_one = 1.0 - 1.0 / 9007199254740992.0;
      const double     u                 = 0.5 * std::erfc(-g / std::sqrt(2.0));
      return std::min(std::max(u, std::numeric_limits<double>::denorm_min()),
                      largest_below_one);
    }

    void
    sample_correlated_field(const WeibullDistribution   &distribution,
                            const std::uint64_t          seed,
                            const double                 correlation_length,
                            const double                *points,
                            const std::size_t            n_points,
                            const std::array<double, 3> &box_min,
                            const std::array<double, 3> &box_max,
                            const std::array<bool, 3>   &varies_along,
                            const double                 evaluation_spacing,
                            double                      *values)
    {
      const GaussianRandomField field(seed,
                                      correlation_length,
                                      box_min,
                                      box_max,
                                      varies_along,
                                      evaluation_spacing);
      field.evaluate(points, n_points, values);
      const long long n = n_points;
#pragma omp parallel for schedule(static)
      for (long long i = 0; i < n; ++i)
        values[i] = distribution.quantile(standard_normal_cdf(values[i]));
    }

    std::vector<double>
    bar_midpoints(const lattice::Lattice &lattice)
    {
      const std::size_t   n = lattice.n_bars();
      std::vector<double> midpoints(3 * n);
      const double       *x = lattice.reference_position.data();
#pragma omp parallel for schedule(static)
      for (long long b = 0; b < (long long)n; ++b)
      {
        const std::size_t n0 = lattice.bar_nodes[2 * b];
        const std::size_t n1 = lattice.bar_nodes[2 * b + 1];
        for (unsigned int d = 0; d < 3; ++d)
          midpoints[3 * b + d] = 0.5 * (x[3 * n0 + d] + x[3 * n1 + d]);
      }
      return midpoints;
    }

    void
    sample_correlated_field(const WeibullDistribution &distribution,
                            const std::uint64_t        seed,
                            const double               correlation_length,
                            const lattice::Lattice    &lattice,
                            double                    *values,
                            const bool uniform_across_single_modules)
    {
      if (lattice.n_bars() > 0 && values == nullptr)
        throw std::invalid_argument(
          "sample_correlated_field: values is a null pointer");
      const lattice::ModuleGrid  &grid = lattice.grid();
      const double                L    = grid.module_size;
      const std::array<double, 3> box_max{
        {grid.n_x * L, grid.n_y * L, grid.n_z * L}};
      const bool                u = uniform_across_single_modules;
      const std::array<bool, 3> varies{
        {!u || grid.n_x > 1, !u || grid.n_y > 1, !u || grid.n_z > 1}};
      const GaussianRandomField field(
        seed, correlation_length, {{0.0, 0.0, 0.0}}, box_max, varies, L / 4);
      const double   *x = lattice.reference_position.data();
      const long long n = lattice.n_bars();
#pragma omp parallel for schedule(static)
      for (long long b = 0; b < n; ++b)
      {
        const std::size_t     n0 = lattice.bar_nodes[2 * b];
        const std::size_t     n1 = lattice.bar_nodes[2 * b + 1];
        std::array<double, 3> p;
        for (unsigned int d = 0; d < 3; ++d)
          p[d] = 0.5 * (x[3 * n0 + d] + x[3 * n1 + d]);
        values[b] = distribution.quantile(standard_normal_cdf(field.value(p)));
      }
    }
  } // namespace random
} // namespace ldemfem
