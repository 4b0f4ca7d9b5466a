#ifndef ldemfem_time_integration_step_kernels_h
#define ldemfem_time_integration_step_kernels_h

#include <cstddef>

namespace ldemfem
{
  namespace time_integration
  {
    /**
     * The vector loops of LatticeDynamics's step (the bar-list fast path of
     * a batch of bars and the half kicks of a chunk of nodes), each compiled
     * once per instruction set (instruction_sets.h) and chosen for the
     * processor at run time (step_kernels). Their file is built with
     * `-fno-math-errno -ffp-contract=off`, so that every set gives the same
     * bits (doc/performance.md).
     */

    /// The arguments of StepKernels::batch_forces(): bar vectors d in,
    /// forces out.
    struct Batch
    {
      /// Number of bars of the batch.
      std::size_t n;
      /// Per bar: the bar vector d (second node minus first) [m], the rest
      /// length [m], the stiffness [N/m] and the stored secant factor
      /// (BarStates).
      const double *dx, *dy, *dz, *l0, *k, *sec;
      /// Per bar: the elastic limit as an elongation [m] (BarStates).
      const float *lim;
      /// Per bar, written: the force on the first node [N] and the
      /// elongation [m].
      double *fx, *fy, *fz, *elongation;
    };

    /// The arguments of the half kicks, over @p n DOFs (3 per node, with
    /// the nodes' masses @p m). The inverse mass per DOF @p im, or, if it
    /// is null, 1/m on the components whose bit is set in @p free (bit d:
    /// component d) and 0 on the others, for every node (inverse_masses()).
    struct Kick
    {
      /// Number of DOFs.
      std::size_t n;
      /// Positions [m] and velocities [m/s] of the DOFs, updated.
      double *x, *v;
      /// Forces [N], inverse masses (or null) and the nodes' masses [kg].
      const double *f, *im, *m;
      /// Half the time step [s], the damping coefficient [1/s], the time
      /// step [s] and \f$1 / (1 + h c)\f$.
      double h, c, dt, implicit;
      /// The free components when @p im is null (bit d: component d).
      unsigned int free = 0;
    };

    /// The vector loops, compiled for one instruction set.
    struct StepKernels
    {
      /// The fast path of a batch of bars: \f$l = |d|\f$, \f$e = l -
      /// l_0\f$, \f$t = k\,(e > 0\ ?\ s : 1)\,e\f$, force \f$(t/l)\,d\f$ on
      /// the first node; whether any bar is past its elastic limit.
      bool (*batch_forces)(const Batch &);
      /// The half kicks, block by block of nodes: the first half kick and
      /// drift, the second half kick, and the pending second half kick of
      /// the last step followed by this step's first and the drift. All
      /// three return \f$\sum m v^2\f$ (before, after, between the kicks).
      double (*kick_drift)(const Kick &);
      /// See #kick_drift.
      double (*second_kick)(const Kick &);
      /// See #kick_drift.
      double (*pending_kick_drift)(const Kick &);
      /// The instruction set ("avx512", "avx2" or "baseline").
      const char *name;
    };

    /// The best StepKernels for this processor (chosen when the program
    /// starts).
    extern const StepKernels step_kernels;
  } // namespace time_integration
} // namespace ldemfem

#endif
