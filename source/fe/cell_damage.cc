#include <ldemfem/fe/cell_damage.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace ldemfem
{
  namespace fe
  {
    using namespace dealii;

    template <int dim>
    CellDamage<dim>::CellDamage(const constitutive::DamageCurve &law,
                                const MPI_Comm                   communicator)
      : law(law)
      , comm(communicator)
    {
    }

    template <int dim>
    void
    CellDamage<dim>::add_cell(
      const std::vector<types::global_dof_index> &cell_dofs,
      const FullMatrix<double>                   &matrix,
      const std::vector<SymmetricTensor<2, dim>> &centre_strain,
      const Point<dim>                           &centre,
      const unsigned int                          active_index)
    {
      const unsigned int n = cell_dofs.size();
      if (n_cell_dofs == 0)
        n_cell_dofs = n;
      if (n != n_cell_dofs || matrix.m() != n || matrix.n() != n
          || centre_strain.size() != n)
        throw std::logic_error("CellDamage: a cell of another size");
      dofs.insert(dofs.end(), cell_dofs.begin(), cell_dofs.end());
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j < n; ++j)
          matrices.push_back(matrix(i, j));
      strains.insert(strains.end(), centre_strain.begin(), centre_strain.end());
      centres.push_back(centre);
      active.push_back(active_index);
      kappa.push_back(0.0);
      damage.push_back(0.0);
      applied.push_back(0.0);
    }

    template <int dim>
    void
    CellDamage<dim>::finish_setup()
    {
      // Every rank's centres, in rank order; sorted by (y, x, z).
      std::vector<double> mine;
      for (const Point<dim> &c : centres)
        for (unsigned int d = 0; d < dim; ++d)
          mine.push_back(c[d]);
      const auto parts = Utilities::MPI::all_gather(comm, mine);
      std::vector<std::array<double, dim>> all;
      std::size_t                          first = 0;
      const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
      for (unsigned int r = 0; r < parts.size(); ++r)
      {
        if (r == rank)
          first = all.size();
        for (std::size_t k = 0; k < parts[r].size(); k += dim)
        {
          std::array<double, dim> c;
          for (unsigned int d = 0; d < dim; ++d)
            c[d] = parts[r][k + d];
          all.push_back(c);
        }
      }
      n_global = all.size();
      std::vector<std::size_t> order(n_global);
      std::iota(order.begin(), order.end(), std::size_t(0));
      const auto key = [](const std::array<double, dim> &c)
      {
        std::array<double, dim> k;
        k[0] = c[1];
        k[1] = c[0];
        if (dim == 3)
          k[dim - 1] = c[dim - 1];
        return k;
      };
      std::sort(order.begin(),
                order.end(),
                [&](std::size_t a, std::size_t b)
                { return key(all[a]) < key(all[b]); });
      std::vector<std::size_t> position(n_global);
      for (std::size_t p = 0; p < n_global; ++p)
        position[order[p]] = p;
      place.resize(centres.size());
      for (std::size_t k = 0; k < centres.size(); ++k)
        place[k] = position[first + k];
    }

    template <int dim>
    double
    CellDamage<dim>::update(const TrilinosWrappers::MPI::Vector &u)
    {
      const unsigned int n       = n_cell_dofs;
      double             pending = 0.0;
      for (std::size_t c = 0; c < kappa.size(); ++c)
      {
        SymmetricTensor<2, dim> eps;
        for (unsigned int i = 0; i < n; ++i)
          eps += u(dofs[c * n + i]) * strains[c * n + i];
        const double equivalent = std::max(0.0, eigenvalues(eps)[0]);
        if (equivalent > kappa[c])
        {
          kappa[c]  = equivalent;
          damage[c] = law.damage(equivalent);
        }
        pending = std::max(pending, damage[c] - applied[c]);
      }
      return pending;
    }

    template <int dim>
    double
    CellDamage<dim>::apply(const TrilinosWrappers::MPI::Vector &u,
                           const TrilinosWrappers::MPI::Vector &u_before)
    {
      const unsigned int n          = n_cell_dofs;
      double             dissipated = 0.0;
      for (std::size_t c = 0; c < kappa.size(); ++c)
        if (damage[c] > applied[c])
        {
          // 1/2 (d' - d) (u^n_c)^T K_c u^{n+1}_c (see the declaration).
          const double *K      = &matrices[c * n * n];
          double        energy = 0.0;
          for (unsigned int i = 0; i < n; ++i)
          {
            double row = 0.0;
            for (unsigned int j = 0; j < n; ++j)
              row += K[i * n + j] * u(dofs[c * n + j]);
            energy += u_before(dofs[c * n + i]) * row;
          }
          dissipated += 0.5 * (damage[c] - applied[c]) * energy;
          applied[c] = damage[c];
        }
      return dissipated;
    }

    template <int dim>
    void
    CellDamage<dim>::assemble(
      const TrilinosWrappers::SparseMatrix &elastic,
      TrilinosWrappers::SparseMatrix       &stiffness,
      const AffineConstraints<double>      &constraints) const
    {
      stiffness.copy_from(elastic);
      const unsigned int                   n = n_cell_dofs;
      FullMatrix<double>                   share(n, n);
      std::vector<types::global_dof_index> indices(n);
      for (std::size_t c = 0; c < applied.size(); ++c)
        if (applied[c] > 0.0)
        {
          for (unsigned int i = 0; i < n; ++i)
          {
            indices[i] = dofs[c * n + i];
            for (unsigned int j = 0; j < n; ++j)
              share(i, j) = -applied[c] * matrices[(c * n + i) * n + j];
          }
          constraints.distribute_local_to_global(share, indices, stiffness);
        }
      stiffness.compress(VectorOperation::add);
    }

    template <int dim>
    std::vector<double>
    CellDamage<dim>::state() const
    {
      std::vector<double> mine;
      for (std::size_t k = 0; k < kappa.size(); ++k)
        mine.insert(mine.end(),
                    {static_cast<double>(place[k]), kappa[k], applied[k]});
      const auto parts = Utilities::MPI::gather(comm, mine, 0);
      if (Utilities::MPI::this_mpi_process(comm) != 0)
        return {};
      std::vector<double> all(2 * n_global, 0.0);
      for (const auto &part : parts)
        for (std::size_t k = 0; k < part.size(); k += 3)
        {
          const auto p      = static_cast<std::size_t>(part[k]);
          all[p]            = part[k + 1];
          all[n_global + p] = part[k + 2];
        }
      return all;
    }

    template <int dim>
    void
    CellDamage<dim>::set_state(const double *values)
    {
      for (std::size_t k = 0; k < kappa.size(); ++k)
      {
        kappa[k]   = values[place[k]];
        damage[k]  = law.damage(kappa[k]);
        applied[k] = values[n_global + place[k]];
      }
    }

    template <int dim>
    Vector<float>
    CellDamage<dim>::cell_damage(const unsigned int n_active) const
    {
      Vector<float> out(n_active);
      for (std::size_t k = 0; k < applied.size(); ++k)
        out[active[k]] = applied[k];
      return out;
    }

    template class CellDamage<2>;
    template class CellDamage<3>;
  } // namespace fe
} // namespace ldemfem
