#ifndef ldemfem_random_correlated_field_h
#define ldemfem_random_correlated_field_h

#include <ldemfem/lattice/lattice.h>
#include <ldemfem/random/weibull_field.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ldemfem
{
  namespace random
  {
    /**
     * A stationary standard Gaussian random field \f$g(\mathbf x)\f$ on a box,
     * with the squared-exponential correlation function
     * \f[
     *   \rho(\mathbf r) = E[g(\mathbf x)\,g(\mathbf x + \mathbf r)]
     *   = \exp\!\left(-|\mathbf r|^2 / \ell^2\right),
     * \f]
     * where \f$\ell\f$ [m] is the correlation length (read from
     * `Material/Correlation length`): the distance at which the correlation
     * has fallen to \f$1/e\f$. Its integral scale
     * \f$\int_0^\infty\rho\,dr\f$ is \f$\frac{\sqrt\pi}{2}\ell = 0.886\ell\f$.
     * See doc/random-field.md.
     *
     * Method: a moving average of white noise with a Gaussian kernel,
     * \f[
     *   g(\mathbf x) = \sum_{a,b,c} k_x(x - a h)\,k_y(y - b h)\,k_z(z - c h)
     *   \,\xi_{abc}, \qquad k(s) \propto \exp(-2 s^2/\ell^2),
     * \f]
     * over the white noise \f$\xi_{abc} \sim N(0,1)\f$ of a grid of spacing
     * \f$h = \ell/4\f$ anchored at the box's lower corner, truncated at
     * \f$|s| \le 4\ell\f$ and scaled so that \f$\sum k^2 = 1\f$ at every
     * point. Because the autocorrelation of \f$\exp(-2s^2/\ell^2)\f$ is
     * \f$\exp(-r^2/\ell^2)\f$, and by Poisson summation the grid sum differs
     * from the integral by a relative \f$2 e^{-\pi^2\ell^2/(4h^2)} =
     * 1.4\cdot10^{-17}\f$, the covariance of this \f$g\f$ between any two
     * points is \f$\rho\f$ to round-off (truncation error below
     * \f$10^{-13}\f$), and \f$g\f$ is exactly N(0, 1) at every point.
     *
     * - Noise (Box-Muller, one pair per two points along x):
     *   \f$\xi_{2p,b,c} = r\cos\theta\f$, \f$\xi_{2p+1,b,c} =
     *   r\sin\theta\f$, \f$r = \sqrt{-2\ln u_1}\f$, \f$\theta = 2\pi
     *   u_2\f$, with \f$u_{1,2}\f$ = uniform_open01(seed, id, 1 or 2) and
     *   id = \f$(p + 2^{20}) + (b + 2^{20}) 2^{21} + (c + 2^{20}) 2^{42}\f$:
     *   the field depends only on the seed, \f$\ell\f$ and the box's lower
     *   corner; not on the box's extent, the order of evaluation, or the
     *   number of threads or ranks.
     * - The sum is evaluated exactly, separably (x, then y, then z), at the
     *   nodes of an evaluation grid of spacing \f$e\f$ (@p
     *   evaluation_spacing) covering the box. A point on a node gets the
     *   exact \f$g\f$ there. A point between nodes gets the multilinear
     *   interpolation of the node values divided by its exact standard
     *   deviation, so it is still exactly N(0, 1), but its correlation with
     *   other points departs from \f$\rho\f$ by up to 0.023 for
     *   \f$e = \ell/4\f$ (the exact value: correlation()). The bar
     *   mid-points of a lattice of module L all lie on the nodes of the grid
     *   \f$e = L/4\f$.
     *
     * An axis along which the field does not vary (@p varies_along false)
     * has a single layer: the field is uniform across the box in that
     * direction (a slab in plane strain).
     *
     * Cost: two Philox draws per noise point (the padded box divided by
     * \f$h^d\f$), 33 multiply-adds per evaluation node and varying axis;
     * memory: one double per evaluation node. Threads (OpenMP) split the work
     * without changing a bit of the result.
     */
    class GaussianRandomField
    {
    public:
      /**
       * Generate the field for @p seed and correlation length
       * @p correlation_length \f$\ell\f$ [m] on the box
       * [@p box_min, @p box_max] [m], at the nodes of a grid of spacing
       * @p evaluation_spacing [m] anchored at @p box_min (0: \f$\ell/4\f$).
       * Throws std::invalid_argument for a non-positive or non-finite
       * \f$\ell\f$, a negative spacing, an inverted box, or more than
       * \f$2^{20}\f$ noise points along an axis.
       */
      GaussianRandomField(const std::uint64_t          seed,
                          const double                 correlation_length,
                          const std::array<double, 3> &box_min,
                          const std::array<double, 3> &box_max,
                          const std::array<bool, 3>   &varies_along
                          = {{true, true, true}},
                          const double evaluation_spacing = 0.0);

      /// The target correlation \f$\rho(r) = \exp(-r^2/\ell^2)\f$ at the
      /// distance @p r [m] for the correlation length @p correlation_length
      /// [m].
      static double target_correlation(const double r,
                                       const double correlation_length);

      /// \f$g(\mathbf p)\f$ [-] at the point @p p [m], which must lie in the
      /// box (up to a relative 1e-9 of the grid; std::invalid_argument
      /// otherwise).
      double value(const std::array<double, 3> &p) const;

      /**
       * \f$g\f$ [-] at @p n_points points: @p points holds 3 coordinates per
       * point [m], @p g receives n_points values. Each value depends only on
       * its point, so any split of the points into calls or threads gives
       * the same bits.
       */
      void evaluate(const double     *points,
                    const std::size_t n_points,
                    double           *g) const;

      /**
       * The exact correlation \f$E[g(\mathbf p)g(\mathbf q)]\f$ of the field
       * as generated (kernel truncation, interpolation and normalisation
       * included): per axis, \f$\sum_{m,n} N_m(p) N_n(q) C_{mn} /
       * (s(p) s(q))\f$ with \f$C_{mn} = \sum_a k_m(a) k_n(a)\f$ the
       * covariance of the nodes, and the product over the axes. Equal to 1
       * for p = q and to \f$\exp(-|\mathbf p - \mathbf q|^2/\ell^2)\f$ within
       * \f$10^{-13}\f$ when both are nodes.
       */
      double correlation(const std::array<double, 3> &p,
                         const std::array<double, 3> &q) const;

      /// Correlation length \f$\ell\f$ [m].
      double
      correlation_length() const
      {
        return ell;
      }

      /// Spacing of the white noise, \f$h = \ell/4\f$ [m].
      double
      noise_spacing() const
      {
        return h;
      }

      /// Spacing e of the evaluation grid [m].
      double
      evaluation_spacing() const
      {
        return e;
      }

      /// Nodes of the evaluation grid along x, y, z (1 along an axis where
      /// the field does not vary).
      std::array<std::size_t, 3>
      n_nodes() const
      {
        return {{axes[0].n_nodes, axes[1].n_nodes, axes[2].n_nodes}};
      }

      /// Noise points drawn (the padded noise grid).
      std::size_t
      n_noise_points() const
      {
        return axes[0].n_noise * axes[1].n_noise * axes[2].n_noise;
      }

      /// Bytes held by this object.
      std::size_t memory_consumption() const;

    private:
      /// The kernel weights of one axis: node v of the evaluation grid sums
      /// the noise indices start[v] .. start[v] + count[v] - 1 with the
      /// weights weight[v * max_taps + t], \f$\sum_t w^2 = 1\f$.
      struct AxisKernel
      {
        std::size_t            n_nodes   = 1;
        long long              min_noise = 0;
        std::size_t            n_noise   = 1;
        std::size_t            max_taps  = 1;
        std::vector<long long> start;
        std::vector<unsigned>  count;
        std::vector<double>    weight;
        /// Covariance of nodes v and v + 1.
        std::vector<double> next_covariance;

        /// Covariance \f$\sum_a k_m(a) k_n(a)\f$ of nodes m and n.
        double covariance(const std::size_t m, const std::size_t n) const;
      };

      /// Lower corner of the box (node (0, 0, 0)) [m].
      std::array<double, 3> origin;
      /// Correlation length, noise and evaluation spacing [m].
      double ell, h, e;
      /// Kernels of x, y, z.
      std::array<AxisKernel, 3> axes;
      /// Node values, index (k n_y + j) n_x + i.
      std::vector<double> node_values;

      void
      build_axis(const unsigned int axis, const bool varies, double extent);

      void generate(const std::uint64_t seed);

      /// Cell index and local coordinate t in [0, 1] of @p p along @p axis.
      void locate(const std::array<double, 3> &p,
                  const unsigned int           axis,
                  std::size_t                 &cell,
                  double                      &t) const;
    };

    /**
     * The standard normal distribution function
     * \f$\Phi(g) = \frac12\mathrm{erfc}(-g/\sqrt2)\f$, limited to
     * \f$[2^{-1074}, 1 - 2^{-53}]\f$ so that a quantile of it is always
     * finite.
     */
    double standard_normal_cdf(const double g);

    /**
     * A spatially correlated Weibull field at @p n_points points: the
     * GaussianRandomField of @p seed, @p correlation_length [m], box
     * [@p box_min, @p box_max] [m], @p varies_along and
     * @p evaluation_spacing [m] (see its constructor) at @p points (3
     * coordinates per point [m]), mapped by
     * \f$v = F^{-1}(\Phi(g))\f$ with \f$F^{-1}\f$ = @p distribution.quantile.
     * Since \f$g\f$ is exactly N(0, 1) at every point, every value has
     * exactly the distribution @p distribution; the values are correlated
     * through \f$g\f$. Fills @p values[0 .. n_points) [units of the
     * distribution].
     */
    void sample_correlated_field(const WeibullDistribution &distribution,
                                 const std::uint64_t        seed,
                                 const double               correlation_length,
                                 const double              *points,
                                 const std::size_t          n_points,
                                 const std::array<double, 3> &box_min,
                                 const std::array<double, 3> &box_max,
                                 const std::array<bool, 3>   &varies_along,
                                 const double evaluation_spacing,
                                 double      *values);

    /// The reference mid-points of all bars of @p lattice, 3 coordinates per
    /// bar [m], in bar order.
    std::vector<double> bar_midpoints(const lattice::Lattice &lattice);

    /**
     * The correlated Weibull field of @p distribution on the bars of
     * @p lattice, for @p seed and correlation length @p correlation_length
     * [m]: one value per bar (lattice.n_bars(), platen links included) at
     * its reference mid-point, into @p values. The box is the block
     * \f$[0, n_x L] \times [0, n_y L] \times [0, n_z L]\f$. With
     * @p uniform_across_single_modules (the default), the field does not
     * vary along an axis of a single module: a one-module-thick slab gets a
     * field in x-y, uniform through the thickness (plane strain); otherwise
     * the field is 3D everywhere. The evaluation grid is \f$e = L/4\f$,
     * whose nodes include every bar mid-point, so every pair of bars has the
     * correlation \f$\rho\f$ of its mid-points' distance, and every value
     * is exactly Weibull. Same seed, same values, whatever the number of
     * ranks or threads.
     */
    void sample_correlated_field(const WeibullDistribution &distribution,
                                 const std::uint64_t        seed,
                                 const double               correlation_length,
                                 const lattice::Lattice    &lattice,
                                 double                    *values,
                                 const bool uniform_across_single_modules
                                 = true);
  } // namespace random
} // namespace ldemfem

#endif
