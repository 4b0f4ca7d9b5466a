#ifndef ldemfem_time_integration_velocity_verlet_h
#define ldemfem_time_integration_velocity_verlet_h

#include <cstddef>

/**
 * @file
 * The one velocity-Verlet step of the code, with mass-proportional damping
 * c [1/s] explicit in the first half kick and implicit in the second
 * (doc/model.md §5): \f$v \mathrel{+}= h (f/m - c v)\f$,
 * \f$x \mathrel{+}= \Delta t\,v\f$, new forces, \f$v = (v + h f/m) / (1 + h
 * c)\f$, \f$h = \Delta t/2\f$; each half kick adds \f$c\,m\,v^2\f$ of its
 * start (the first) or its end (the second) to a damping sum, whose
 * \f$h\sum\f$ over both halves is the step's damping work. Used by the FE
 * far field (fe::FarField::step()), the rigid platens that tilt
 * (loading::TiltingPlatens, and the far field's), and the plain reference
 * step (ReferenceStep). The lattice's own step computes the same operations
 * in its fused, vectorised loops (step_kernels.cc), checked bit for bit
 * against ReferenceStep. No deal.II.
 */

namespace ldemfem
{
  namespace time_integration
  {
    namespace velocity_verlet
    {
      /// The second half kick's factor \f$1/(1 + h c)\f$.
      inline double
      implicit_factor(const double h, const double c)
      {
        return 1.0 / (1.0 + h * c);
      }

      /**
       * The first half kick and the drift of @p n DOFs with positions
       * @p x [m], velocities @p v [m/s], forces @p f [N], inverse masses
       * @p im [1/kg] (0 where a DOF does not move freely) and masses @p m
       * [kg]; adds \f$c\,m\,v^2\f$ of each before its kick to @p damping.
       */
      inline void
      first_half_kick_drift(const std::size_t n,
                            double *__restrict x,
                            double *__restrict v,
                            const double *__restrict f,
                            const double *__restrict im,
                            const double *__restrict m,
                            const double h,
                            const double c,
                            const double dt,
                            double      &damping)
      {
        for (std::size_t i = 0; i < n; ++i)
        {
          damping += c * m[i] * v[i] * v[i];
          v[i] += h * (f[i] * im[i] - c * v[i]);
          x[i] += dt * v[i];
        }
      }

      /// The second half kick of the same DOFs with the new forces @p f,
      /// @p implicit = implicit_factor(); adds \f$c\,m\,v^2\f$ of each after
      /// its kick to @p damping.
      inline void
      second_half_kick(const std::size_t n,
                       double *__restrict v,
                       const double *__restrict f,
                       const double *__restrict im,
                       const double *__restrict m,
                       const double h,
                       const double c,
                       const double implicit,
                       double      &damping)
      {
        for (std::size_t i = 0; i < n; ++i)
        {
          v[i] = (v[i] + h * f[i] * im[i]) * implicit;
          damping += c * m[i] * v[i] * v[i];
        }
      }

      /**
       * The first half kick and drift of rigid platens that rotate: any
       * range of objects with `inertia` J [kg m^2], `spin` [rad/s],
       * `rotation` [rad] and `moment` M [N m]:
       * \f$\dot\theta \mathrel{+}= h (M/J - c \dot\theta)\f$,
       * \f$\theta \mathrel{+}= \Delta t\,\dot\theta\f$; adds
       * \f$c J \dot\theta^2\f$ before the kick to @p damping.
       */
      template <typename Platens>
      inline void
      platens_first_half_kick(Platens     &platens,
                              const double h,
                              const double c,
                              const double dt,
                              double      &damping)
      {
        for (auto &p : platens)
        {
          damping += c * p.inertia * p.spin * p.spin;
          p.spin += h * (p.moment / p.inertia - c * p.spin);
          p.rotation += dt * p.spin;
        }
      }

      /// Their second half kick with the new moments:
      /// \f$\dot\theta = (\dot\theta + h M/J)/(1 + h c)\f$; adds
      /// \f$c J \dot\theta^2\f$ after it to @p damping.
      template <typename Platens>
      inline void
      platens_second_half_kick(Platens     &platens,
                               const double h,
                               const double c,
                               double      &damping)
      {
        const double implicit = implicit_factor(h, c);
        for (auto &p : platens)
        {
          p.spin = (p.spin + h * p.moment / p.inertia) * implicit;
          damping += c * p.inertia * p.spin * p.spin;
        }
      }
    } // namespace velocity_verlet
  }   // namespace time_integration
} // namespace ldemfem

#endif
