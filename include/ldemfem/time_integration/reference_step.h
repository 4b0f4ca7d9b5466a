#ifndef ldemfem_time_integration_reference_step_h
#define ldemfem_time_integration_reference_step_h

#include <ldemfem/lattice/lattice.h>

#include <cstddef>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    class LatticeDynamics;

    /**
     * The plain serial lattice step that LatticeDynamics's fused, threaded
     * and vectorised steps must reproduce bit for bit (doc/performance.md):
     * one loop over the bars in bar order, every bar through the bilinear
     * law (constitutive::secant_factor() at strain \f$(l - l_0)/l_0\f$), its
     * force \f$g\,d\f$ with \f$g = k\,s\,(l - l_0)/l\f$ added to the first
     * node and taken from the second as the loop goes; velocity Verlet with
     * the first half kick explicit in the damping,
     * \f$v \mathrel{+}= h (f/m - c v)\f$, \f$x \mathrel{+}= \Delta t\,v\f$,
     * the driven DOFs set to their reference plus the grip's displacement,
     * and the second half kick implicit, \f$v = (v + h f/m) / (1 + h c)\f$,
     * \f$h = \Delta t / 2\f$ (velocity_verlet.h). As the first implementation
     * of LatticeDynamics was; kept as the reference of the tests
     * (tests/unit/threads_test.cc), not for speed.
     *
     * It handles free, fixed and driven DOFs (DofKind), the grips moving
     * every driven DOF by the same displacement: fixed or frictionless
     * grips, not followers or platens. No deal.II.
     */
    class ReferenceStep
    {
    public:
      /**
       * The lattice @p lat at rest in its reference positions, with the
       * stiffnesses, strengths and DOF kinds @p dynamics has now (its bar
       * states and grips applied), undamaged; its forces computed.
       */
      ReferenceStep(const lattice::Lattice &lat,
                    const LatticeDynamics  &dynamics);

      /// One step of @p dt [s] with damping @p c [1/s], the driven DOFs at
      /// displacement @p u [m] at its end.
      void step(const double dt, const double c, const double u);

      /// Positions, velocities and forces, 3 per node [m, m/s, N].
      std::vector<double> x, v, f;
      /// The velocities after the last step's first half kick [m/s].
      std::vector<double> v_half;
      /// The damage history per bar: the largest strain reached (also below
      /// \f$\varepsilon_p\f$, which LatticeDynamics does not track).
      std::vector<double> kappa;

    private:
      /// The bar forces at x, into f.
      void forces();

      const lattice::Lattice  &lattice;
      std::vector<double>      inverse_mass, dof_mass, stiffness, eps_p, eps_r;
      std::vector<std::size_t> driven;
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
