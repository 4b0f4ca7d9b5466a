#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/core/coupling_band.h>
#include <ldemfem/core/simulator.h>
#include <ldemfem/model/full_lattice.h>
#include <ldemfem/model/hybrid.h>
#include <ldemfem/model/model.h>
#include <ldemfem/random/correlated_field.h>

#include <mpi.h>

#include <cstdlib>
#include <stdexcept>

namespace ldemfem
{
  namespace model
  {
    Model::Model(const Parameters                 &prm,
                 std::unique_ptr<lattice::Lattice> lattice,
                 const double                      cross_section,
                 MPI_Comm                          communicator)
      : lattice_(std::move(lattice))
      , section(cross_section)
      , comm(communicator)
    {
      const MaterialParameters &m = prm.material;
      const std::size_t         n = lattice_->n_bars();
      std::vector<double>       gf(n), eps_p(n), eps_r(n);
      const auto                weibull
        = random::WeibullDistribution::from_mean_cv(m.mean_fracture_energy,
                                                    m.fracture_energy_cv);
      if (m.correlation_length > 0.0)
        random::sample_correlated_field(
          weibull, prm.random_seed, m.correlation_length, *lattice_, gf.data());
      else
        random::sample_field(weibull, prm.random_seed, 0, n, gf.data());
      realised_gf = random::sample_statistics(gf.data(), n);
      for (std::size_t b = 0; b < n; ++b)
      {
        eps_p[b] = constitutive::critical_strain(gf[b],
                                                 m.characteristic_length,
                                                 m.youngs_modulus);
        eps_r[b] = eps_p[b]
                   * constitutive::limit_strain_ratio(m.characteristic_length,
                                                      lattice_->module_area.phi,
                                                      lattice_->rest_length(b));
      }
      dynamics_ = std::make_unique<time_integration::LatticeDynamics>(
        *lattice_, m.youngs_modulus, std::move(eps_p), std::move(eps_r));

      // With more than one MPI rank: the ranks share the lattice in y-slabs
      // (LatticeDynamics::set_communicator()).
      int initialised = 0, n_ranks = 1;
      MPI_Initialized(&initialised);
      if (initialised)
        MPI_Comm_size(comm, &n_ranks);
      if (n_ranks == 1)
        return;
      if (std::getenv("OMP_NUM_THREADS") == nullptr)
        dynamics_->set_n_threads(1);
      try
      {
        dynamics_->set_communicator(comm);
      }
      catch (const std::invalid_argument &e)
      {
        throw InputError(e.what());
      }
    }

    Model::~Model() = default;

    bool
    Model::is_root() const
    {
      int initialised = 0, rank = 0;
      MPI_Initialized(&initialised);
      if (initialised)
        MPI_Comm_rank(comm, &rank);
      return rank == 0;
    }

    std::unique_ptr<Model>
    make_model(const Parameters                &prm,
               MPI_Comm                         communicator,
               const constitutive::DamageCurve &far_field_law)
    {
      if (prm.coupling.enabled && coupling_band(prm).hybrid)
        return std::make_unique<Hybrid>(prm, communicator, far_field_law);
      return std::make_unique<FullLattice>(prm, communicator);
    }
  } // namespace model
} // namespace ldemfem
