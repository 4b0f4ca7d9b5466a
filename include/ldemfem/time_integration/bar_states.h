#ifndef ldemfem_time_integration_bar_states_h
#define ldemfem_time_integration_bar_states_h

#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/time_integration/structured_rows.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace ldemfem
{
  namespace time_integration
  {
    class LatticeDynamics;
    class StepSchedule;

    /**
     * The bars of LatticeDynamics: their law's parameters (stiffness
     * \f$k = EA/l_0\f$, critical strain \f$\varepsilon_p\f$, limit strain
     * \f$\varepsilon_r\f$), their history \f$\kappa\f$, and the state the
     * step's fast path reads in their place (the secant factor and the
     * elastic limit as an elongation, see the class documentation of
     * LatticeDynamics), with the bilinear law the step calls for a bar past
     * its limit (law_tension(), and PastLimit for StructuredRows).
     *
     * The parameters and histories are read through stiffness(), eps_p(),
     * eps_r(), kappa() and changed only by the edits below; an edit takes
     * effect at the dynamics' first step and at every
     * LatticeDynamics::update_forces(), which store the fast path's state
     * anew.
     *
     * The stored state is in bar order, or, in the structured step
     * (lay_out()), in StructuredRows's slot order with \f$k s\f$ in place of
     * s. Plain arrays, no deal.II.
     */
    class BarStates
    {
    public:
      /**
       * The bars of @p lattice with Young's modulus @p youngs_modulus [Pa]
       * (\f$k = E A / l_0\f$), critical strains @p eps_p and limit strains
       * @p eps_r (one per bar; else throws std::invalid_argument), all
       * undamaged (\f$\kappa = 0\f$).
       */
      BarStates(const lattice::Lattice &lattice,
                const double            youngs_modulus,
                std::vector<double>     eps_p,
                std::vector<double>     eps_r);

      /// Axial stiffness \f$E A / l_0\f$ per bar [N/m] (scale_stiffness()).
      const std::vector<double> &
      stiffness() const
      {
        return stiffness_;
      }

      /// Critical strain per bar.
      const std::vector<double> &
      eps_p() const
      {
        return eps_p_;
      }

      /// Limit strain per bar.
      const std::vector<double> &
      eps_r() const
      {
        return eps_r_;
      }

      /**
       * The damage history per bar: the largest tensile strain reached once
       * it passed \f$\varepsilon_p\f$. While a bar is undamaged it keeps its
       * initial value (0) because the fast path does not track strains below
       * the elastic limit; the law needs no more (a bar is damaged when
       * \f$\kappa > \varepsilon_p\f$, broken when
       * \f$\kappa \ge \varepsilon_r\f$).
       */
      const std::vector<double> &
      kappa() const
      {
        return kappa_;
      }

      /// Multiply the stiffness of bar @p b by @p factor (e.g. the
      /// bridging-domain weight \f$\alpha\f$; before the first step).
      void
      scale_stiffness(const std::size_t b, const double factor)
      {
        stiffness_[b] *= factor;
      }

      /// Make bar @p b elastic for ever: \f$\varepsilon_p = \varepsilon_r\f$
      /// = the largest double (e.g. in the hybrid's overlap).
      void make_elastic(const std::size_t b);

      /// Set the history \f$\kappa\f$ of bar @p b.
      void
      set_kappa(const std::size_t b, const double value)
      {
        kappa_[b] = value;
      }

      /// The histories to read into in place (restoring a checkpoint,
      /// gathering the ranks' bars); one per bar.
      std::vector<double> &
      kappa_in_place()
      {
        return kappa_;
      }

      /// Whether bar @p b is damaged or broken (\f$\kappa >
      /// \varepsilon_p\f$).
      bool
      damaged(const std::size_t b) const
      {
        return kappa_[b] > eps_p_[b];
      }

      /// Whether bar @p b is broken (\f$\kappa \ge \varepsilon_r\f$).
      bool
      broken(const std::size_t b) const
      {
        return kappa_[b] >= eps_r_[b];
      }

      /// Bytes held by the arrays of this object.
      std::size_t memory_consumption() const;

      /// The law as StructuredRows::row_forces() calls it: law_tension(),
      /// counting new damage and breaks into two counters.
      class PastLimit;

    private:
      // The step (LatticeDynamics and its schedule) reads the stored state
      // and calls the law.
      friend class LatticeDynamics;
      friend class StepSchedule;

      /**
       * Keep the stored state by rows (@p by_rows, the structured step: slot
       * order, \f$k s\f$ and a copy of the stiffnesses) or by the bar list
       * (bar order, s, and the rest lengths for its vector loop). The state
       * itself is stored by store() afterwards.
       */
      void lay_out(const bool by_rows);

      /// Whether the stored state is kept by rows (lay_out()).
      bool
      structured() const
      {
        return by_rows;
      }

      /// The largest float not above @p x.
      static float
      float_not_above(const double x)
      {
        float f = static_cast<float>(x);
        if (static_cast<double>(f) > x)
          f = std::nextafter(f, -std::numeric_limits<float>::infinity());
        return f;
      }

      /// The elastic limit of bar @p b as an elongation, rounded down to a
      /// float.
      float
      elongation_limit(const std::size_t b) const
      {
        // The fast path must only see bars for which the law gives s without
        // changing kappa, i.e. strain = fl(e / l0) <= max(eps_p, kappa). That
        // holds if e <= limit * l0 exactly; round the product down.
        const double limit   = std::max(eps_p_[b], kappa_[b]);
        const double product = limit * lattice.rest_length(b);
        return float_not_above(product > 0.0 ? std::nextafter(product, 0.0)
                                             : product);
      }

      /// Store the secant factor and elastic limit of bar @p b at @p slot
      /// (see #secant) from its kappa, eps_p, eps_r and stiffness.
      void
      store(const std::size_t b, const std::size_t slot)
      {
        double       kappa_b = kappa_[b];
        const double s
          = constitutive::secant_factor(kappa_b, kappa_b, eps_p_[b], eps_r_[b]);
        const float m = elongation_limit(b);
        if (structured())
        {
          secant[slot]         = stiffness_[b] * s;
          elastic_limit[slot]  = kappa_[b] > eps_p_[b] ? -m : m;
          slot_stiffness[slot] = stiffness_[b];
        }
        else
        {
          secant[slot]        = s;
          elastic_limit[slot] = m;
        }
      }

      /// Whether elongation @p elongation [m] is within the elastic limit
      /// stored at @p slot (the fast path's tension holds).
      bool
      within_limit(const std::size_t slot, const double elongation) const
      {
        const float m = elastic_limit[slot];
        return elongation
               <= static_cast<double>(structured() ? std::fabs(m) : m);
      }

      /// \f$k\,(e > 0\ ?\ s : 1)\,e\f$ [N] of bar @p b (state at @p slot)
      /// at elongation @p elongation [m] within its limit.
      double
      fast_tension(const std::size_t b,
                   const std::size_t slot,
                   const double      elongation) const
      {
        // Both give k (e > 0 ? s : 1) e with the same rounding: the stored
        // factor is k s, and s = 1 while undamaged (limit not negative).
        if (structured())
          return elongation > 0.0 || elastic_limit[slot] >= 0.0f
                   ? secant[slot] * elongation
                   : slot_stiffness[slot] * elongation;
        return stiffness_[b] * (elongation > 0.0 ? secant[slot] : 1.0)
               * elongation;
      }

      /// The tension [N] of bar @p b (state at @p slot) at elongation
      /// @p elongation [m] with its current history, changing nothing.
      double
      current_tension(const std::size_t b,
                      const std::size_t slot,
                      const double      elongation) const
      {
        if (within_limit(slot, elongation))
          return fast_tension(b, slot, elongation);
        double k = kappa_[b];
        return stiffness_[b]
               * constitutive::secant_factor(
                 elongation / lattice.rest_length(b), k, eps_p_[b], eps_r_[b])
               * elongation;
      }

      /**
       * The bilinear law for bar @p b, whose secant factor and elastic
       * limit are at @p slot, at elongation @p elongation [m]: updates kappa
       * and the stored state, adds the bar to @p damaged or @p broken if it
       * became so, returns the tension [N]. The slow path of the step, out
       * of line (bar_states.cc), as it was before the split.
       */
      double law_tension(const std::size_t b,
                         const std::size_t slot,
                         const double      elongation,
                         std::size_t      &damaged,
                         std::size_t      &broken);

      const lattice::Lattice &lattice;
      std::vector<double>     stiffness_, eps_p_, eps_r_, kappa_;
      bool                    by_rows = false;

      /**
       * Per bar, at LatticeDynamics::state_slot(): by the bar list, the
       * secant factor s (1 while undamaged). In the structured step
       * \f$k s\f$ (k = stiffness()), the fast path's tension \f$k s e\f$ in
       * tension, and also in compression while the bar is undamaged
       * (s = 1): an undamaged bar moves 12 bytes instead of 20.
       */
      std::vector<double> secant;
      /// Per bar, at the same slot: the elastic limit as an elongation [m],
      /// rounded down; in the structured step negated once the bar is
      /// damaged (in compression it then takes \f$k e\f$ with k from
      /// #slot_stiffness).
      std::vector<float> elastic_limit;
      /// The structured step: the stiffnesses in slot order (taken in with
      /// the bar states), read only for damaged bars in compression.
      std::vector<double> slot_stiffness;
      /// The bar-list step: lattice::Lattice::rest_length() of every bar, in
      /// bar order, for its vector loop (looking the kinds' lengths up there
      /// cost it 3-6 %); empty in the structured step, which does not need
      /// them.
      std::vector<double> bar_rest_length;
    };

    class BarStates::PastLimit final : public PastLimitLaw
    {
    public:
      /// The law of @p bars, counting into @p damaged and @p broken.
      PastLimit(BarStates &bars, std::size_t &damaged, std::size_t &broken)
        : bars(bars)
        , damaged(damaged)
        , broken(broken)
      {
      }

      /// BarStates::law_tension() of bar @p bar at @p slot.
      double
      tension(const std::size_t bar,
              const std::size_t slot,
              const double      elongation) override
      {
        return bars.law_tension(bar, slot, elongation, damaged, broken);
      }

    private:
      BarStates   &bars;
      std::size_t &damaged, &broken;
    };
  } // namespace time_integration
} // namespace ldemfem

#endif
