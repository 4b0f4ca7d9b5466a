#include <ldemfem/time_integration/bar_states.h>

#include <cfloat>
#include <stdexcept>

namespace ldemfem
{
  namespace time_integration
  {
    BarStates::BarStates(const lattice::Lattice &lattice_,
                         const double            youngs_modulus,
                         std::vector<double>     eps_p,
                         std::vector<double>     eps_r)
      : lattice(lattice_)
      , stiffness_(lattice_.n_bars())
      , eps_p_(std::move(eps_p))
      , eps_r_(std::move(eps_r))
      , kappa_(lattice_.n_bars(), 0.0)
      , secant(lattice_.n_bars(), 1.0)
      , elastic_limit(lattice_.n_bars(), 0.0f)
    {
      if (eps_p_.size() != lattice.n_bars()
          || eps_r_.size() != lattice.n_bars())
        throw std::invalid_argument("one eps_p and one eps_r per bar needed");
      for (std::size_t b = 0; b < lattice.n_bars(); ++b)
        stiffness_[b]
          = youngs_modulus * lattice.area[b] / lattice.rest_length(b);
    }

    double
    BarStates::law_tension(const std::size_t b,
                           const std::size_t slot,
                           const double      elongation,
                           std::size_t      &damaged,
                           std::size_t      &broken)
    {
      const double strain      = elongation / lattice.rest_length(b);
      double      &k           = kappa_[b];
      const bool   was_damaged = k > eps_p_[b];
      const bool   was_broken  = k >= eps_r_[b];
      const double s
        = constitutive::secant_factor(strain, k, eps_p_[b], eps_r_[b]);
      damaged += (k > eps_p_[b]) && !was_damaged;
      broken += (k >= eps_r_[b]) && !was_broken;
      store(b, slot);
      return stiffness_[b] * s * elongation;
    }

    void
    BarStates::make_elastic(const std::size_t b)
    {
      eps_p_[b] = DBL_MAX;
      eps_r_[b] = DBL_MAX;
    }

    void
    BarStates::lay_out(const bool structured)
    {
      by_rows = structured;
      if (by_rows)
      {
        slot_stiffness.resize(lattice.n_bars());
        std::vector<double>().swap(bar_rest_length);
      }
      else
      {
        std::vector<double>().swap(slot_stiffness);
        if (bar_rest_length.size() != lattice.n_bars()) // once: they are fixed
        {
          bar_rest_length.resize(lattice.n_bars());
          for (std::size_t b = 0; b < lattice.n_bars(); ++b)
            bar_rest_length[b] = lattice.rest_length(b);
        }
      }
    }

    std::size_t
    BarStates::memory_consumption() const
    {
      const auto bytes
        = [](const auto &v) { return v.capacity() * sizeof(v[0]); };
      return bytes(stiffness_) + bytes(eps_p_) + bytes(eps_r_) + bytes(kappa_)
             + bytes(secant) + bytes(elastic_limit) + bytes(slot_stiffness)
             + bytes(bar_rest_length);
    }
  } // namespace time_integration
} // namespace ldemfem
