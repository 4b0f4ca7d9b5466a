/**
 * @file
 * The vector loops of the lattice step, per instruction set (step_kernels.h).
 */

#include <ldemfem/time_integration/instruction_sets.h>
#include <ldemfem/time_integration/step_kernels.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace ldemfem
{
  namespace time_integration
  {
    namespace
    {
      /**
       * Add \f$m_n |v_n|^2\f$ of nodes [@p n0, @p n1) to eight partial sums
       * @p acc, node n to sum (n - n0) mod 8: a loop the compiler
       * vectorises. Called on consecutive ranges whose starts are multiples
       * of 8 apart, it sums each node into the same partial sum as one call.
       */
      inline __attribute__((always_inline)) void
      add_mass_weighted_v2(double           *acc,
                           const double     *m,
                           const double     *v,
                           const std::size_t n0,
                           const std::size_t n1)
      {
        std::size_t n = n0;
        const auto  q = [m, v](const std::size_t i)
        {
          const double *w = v + 3 * i;
          return m[i] * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        };
        for (; n + 8 <= n1; n += 8)
          for (unsigned int k = 0; k < 8; ++k)
            acc[k] += q(n + k);
        for (unsigned int k = 0; n < n1; ++n, ++k)
          acc[k] += q(n);
      }

      /// The partial sums of add_mass_weighted_v2() in a fixed tree.
      inline __attribute__((always_inline)) double
      sum_of(const double *acc)
      {
        return ((acc[0] + acc[1]) + (acc[2] + acc[3]))
               + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
      }

      /// Nodes per block of the kicks with damping sums (a multiple of 8).
      constexpr std::size_t kick_block = 64;

      /**
       * The fast path of a batch of bars with bar vectors d: \f$l = |d|\f$,
       * \f$e = l - l_0\f$, \f$t = k\,(e > 0\ ?\ s : 1)\,e\f$, force
       * \f$(t/l)\,d\f$ on the first node. Returns whether any bar has
       * \f$e\f$ above its elastic limit. The loop has no branch, so the
       * compiler vectorises it.
       */
      inline __attribute__((always_inline)) bool
      batch_forces_loop(const std::size_t n,
                        const double *__restrict dx,
                        const double *__restrict dy,
                        const double *__restrict dz,
                        const double *__restrict l0,
                        const double *__restrict k,
                        const double *__restrict sec,
                        const float *__restrict lim,
                        double *__restrict fx,
                        double *__restrict fy,
                        double *__restrict fz,
                        double *__restrict el)
      {
        int past = 0;
        for (std::size_t j = 0; j < n; ++j)
        {
          const double l
            = std::sqrt(dx[j] * dx[j] + dy[j] * dy[j] + dz[j] * dz[j]);
          const double e  = l - l0[j];
          const double sj = sec[j];
          const double s  = e > 0.0 ? sj : 1.0;
          const double t  = k[j] * s * e;
          const double g  = t / l;
          fx[j]           = g * dx[j];
          fy[j]           = g * dy[j];
          fz[j]           = g * dz[j];
          el[j]           = e;
          past |= e > static_cast<double>(lim[j]);
        }
        return past != 0;
      }

      inline __attribute__((always_inline)) bool
      batch_forces_body(const Batch &p)
      {
        return batch_forces_loop(p.n,
                                 p.dx,
                                 p.dy,
                                 p.dz,
                                 p.l0,
                                 p.k,
                                 p.sec,
                                 p.lim,
                                 p.fx,
                                 p.fy,
                                 p.fz,
                                 p.elongation);
      }

      /**
       * The inverse mass per DOF of the @p n nodes of masses @p m (all
       * positive) into @p out: \f$1/m\f$ on the components whose bit is set
       * in @p free, 0 on the others; the values
       * DofTable::cache_inverse_masses() stores for such nodes, bit
       * for bit, computed in cache instead of read from memory.
       */
      inline __attribute__((always_inline)) const double *
      inverse_masses(const double *__restrict m,
                     const std::size_t  n,
                     const unsigned int free,
                     double *__restrict out)
      {
        alignas(64) double inv[kick_block];
        for (std::size_t j = 0; j < n; ++j)
          inv[j] = 1.0 / m[j];
        // The pattern as constants, so that the compiler vectorises the
        // spread: plane strain (x, y free) and all free, then any other.
        const auto spread = [&](const auto fx, const auto fy, const auto fz)
        {
          for (std::size_t j = 0; j < n; ++j)
          {
            out[3 * j]     = fx ? inv[j] : 0.0;
            out[3 * j + 1] = fy ? inv[j] : 0.0;
            out[3 * j + 2] = fz ? inv[j] : 0.0;
          }
        };
        using yes = std::true_type;
        using no  = std::false_type;
        if (free == 3u)
          spread(yes(), yes(), no());
        else if (free == 7u)
          spread(yes(), yes(), yes());
        else
          spread(free & 1u, free & 2u, free & 4u);
        return out;
      }

      /// First half kick with explicit damping and drift:
      /// \f$v \mathrel{+}= h (f/m - c v)\f$, \f$x \mathrel{+}= \Delta t\,v\f$.
      inline __attribute__((always_inline)) void
      kick_drift_loop(const std::size_t n,
                      double *__restrict x,
                      double *__restrict v,
                      const double *__restrict f,
                      const double *__restrict im,
                      const double h,
                      const double c,
                      const double dt)
      {
        for (std::size_t i = 0; i < n; ++i)
        {
          v[i] += h * (f[i] * im[i] - c * v[i]);
          x[i] += dt * v[i];
        }
      }

      /// Second half kick with implicit damping:
      /// \f$v = (v + h f/m) / (1 + h c)\f$.
      inline __attribute__((always_inline)) void
      second_kick_loop(const std::size_t n,
                       double *__restrict v,
                       const double *__restrict f,
                       const double *__restrict im,
                       const double h,
                       const double implicit)
      {
        for (std::size_t i = 0; i < n; ++i)
          v[i] = (v[i] + h * f[i] * im[i]) * implicit;
      }

      /**
       * The half kicks over the nodes of @p p, block by block (kick_block
       * nodes, in cache): the second half kick of the last step
       * (second_kick_loop()) if @p second, then \f$\sum m v^2\f$ of the
       * block, then the first half kick and drift of this step
       * (kick_drift_loop()) if @p first. Returns \f$\sum m v^2\f$ between
       * the two, the same sum either way (the same blocks, the same order).
       */
      template <bool second, bool first>
      inline __attribute__((always_inline)) double
      kick_body(const Kick &p)
      {
        double            acc[8] = {};
        const std::size_t nodes  = p.n / 3;
        for (std::size_t b0 = 0; b0 < nodes; b0 += kick_block)
        {
          const std::size_t  b1 = std::min(nodes, b0 + kick_block), o = 3 * b0;
          alignas(64) double block_im[3 * kick_block];
          const double      *im
            = p.im != nullptr
                ? p.im + o
                : inverse_masses(p.m + b0, b1 - b0, p.free, block_im);
          if constexpr (second)
            second_kick_loop(
              3 * (b1 - b0), p.v + o, p.f + o, im, p.h, p.implicit);
          add_mass_weighted_v2(acc, p.m, p.v, b0, b1);
          if constexpr (first)
            kick_drift_loop(
              3 * (b1 - b0), p.x + o, p.v + o, p.f + o, im, p.h, p.c, p.dt);
        }
        return sum_of(acc);
      }

      // Each loop for each instruction set (instruction_sets.h).
#define LDEMFEM_KERNELS(suffix, attribute)                    \
  attribute bool batch_forces_##suffix(const Batch &p)        \
  {                                                           \
    return batch_forces_body(p);                              \
  }                                                           \
  attribute double kick_drift_##suffix(const Kick &p)         \
  {                                                           \
    return kick_body<false, true>(p);                         \
  }                                                           \
  attribute double second_kick_##suffix(const Kick &p)        \
  {                                                           \
    return kick_body<true, false>(p);                         \
  }                                                           \
  attribute double pending_kick_drift_##suffix(const Kick &p) \
  {                                                           \
    return kick_body<true, true>(p);                          \
  }
      LDEMFEM_FOR_EACH_INSTRUCTION_SET(LDEMFEM_KERNELS)
#undef LDEMFEM_KERNELS

      /// The best kernels for this processor.
      StepKernels
      select_kernels()
      {
        return {LDEMFEM_CHOOSE(batch_forces),
                LDEMFEM_CHOOSE(kick_drift),
                LDEMFEM_CHOOSE(second_kick),
                LDEMFEM_CHOOSE(pending_kick_drift),
                name(best_instruction_set())};
      }

    } // namespace

    const StepKernels step_kernels = select_kernels();
  } // namespace time_integration
} // namespace ldemfem
