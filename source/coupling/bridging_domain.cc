#include <ldemfem/coupling/bridging_domain.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ldemfem
{
  namespace coupling
  {
    using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

    class BridgingDomain::Impl
    {
    public:
      /// Lattice DOF of each active constraint.
      std::vector<std::size_t> dofs;
      /// \f$1/m\f$ of those lattice DOFs.
      Eigen::VectorXd lattice_inverse_mass;
      /// N restricted to the active rows; \f$M_{fe}^{-1}\f$ on its columns.
      SparseMatrix    N;
      Eigen::VectorXd fe_inverse_mass;
      /// FE DOFs with a nonzero column of N.
      std::vector<Eigen::Index>                          fe_dofs;
      ConstraintSolver                                   solver;
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
      Eigen::VectorXd                                    row_sum;
      /// Current and previous constraint forces \f$\lambda\f$ [N].
      Eigen::VectorXd lambda, lambda_old;
      /// Positions at the last constraint_work() call.
      Eigen::VectorXd x_lattice_old, x_fe_old;
      bool            started = false;
      Eigen::VectorXd r, mu, impulse;
      double          last_correction = 0.0;

      /// r = v_lat - N v_fe on the active rows.
      void
      residual(const double *v_lattice, const double *v_fe)
      {
        const Eigen::Map<const Eigen::VectorXd> vf(v_fe, N.cols());
        r = -(N * vf);
        for (std::size_t i = 0; i < dofs.size(); ++i)
          r[i] += v_lattice[dofs[i]];
      }

      Eigen::VectorXd
      solve(const Eigen::VectorXd &b) const
      {
        if (solver == ConstraintSolver::exact)
          return ldlt.solve(b);
        return b.cwiseQuotient(row_sum);
      }
    };

    BridgingDomain::BridgingDomain(
      const std::vector<std::size_t> &lattice_dofs,
      const std::vector<double>      &lattice_inverse_mass,
      const std::vector<MatrixEntry> &interpolation,
      const std::vector<double>      &fe_inverse_mass,
      const ConstraintSolver          solver)
      : impl(std::make_unique<Impl>())
    {
      Impl &d  = *impl;
      d.solver = solver;
      // Active rows: lattice DOFs that move freely.
      std::vector<long> active(lattice_dofs.size(), -1);
      for (std::size_t k = 0; k < lattice_dofs.size(); ++k)
      {
        if (lattice_dofs[k] >= lattice_inverse_mass.size())
          throw std::invalid_argument("bridging: lattice DOF out of range");
        if (lattice_inverse_mass[lattice_dofs[k]] > 0.0)
        {
          active[k] = static_cast<long>(d.dofs.size());
          d.dofs.push_back(lattice_dofs[k]);
        }
      }
      const std::size_t n_c  = d.dofs.size();
      const std::size_t n_fe = fe_inverse_mass.size();
      d.lattice_inverse_mass.resize(n_c);
      for (std::size_t i = 0; i < n_c; ++i)
        d.lattice_inverse_mass[i] = lattice_inverse_mass[d.dofs[i]];
      d.fe_inverse_mass
        = Eigen::Map<const Eigen::VectorXd>(fe_inverse_mass.data(), n_fe);

      std::vector<Eigen::Triplet<double>> t;
      t.reserve(interpolation.size());
      std::vector<bool> used(n_fe, false);
      for (const MatrixEntry &e : interpolation)
      {
        if (e.row >= lattice_dofs.size() || e.column >= n_fe)
          throw std::invalid_argument("bridging: entry of N out of range");
        if (active[e.row] >= 0)
        {
          t.emplace_back(active[e.row], e.column, e.value);
          used[e.column] = true;
        }
      }
      for (std::size_t j = 0; j < n_fe; ++j)
        if (used[j])
          d.fe_dofs.push_back(j);
      d.N.resize(n_c, n_fe);
      d.N.setFromTriplets(t.begin(), t.end());

      // A = N M_fe^-1 N^T + M_lat^-1.
      Eigen::SparseMatrix<double> A
        = d.N * d.fe_inverse_mass.asDiagonal() * d.N.transpose();
      for (std::size_t i = 0; i < n_c; ++i)
        A.coeffRef(i, i) += d.lattice_inverse_mass[i];
      if (solver == ConstraintSolver::exact)
      {
        d.ldlt.compute(A);
        if (d.ldlt.info() != Eigen::Success)
          throw std::runtime_error("bridging: factorisation of A failed");
      }
      else
      {
        d.row_sum = A * Eigen::VectorXd::Ones(n_c);
        if (n_c > 0 && !(d.row_sum.minCoeff() > 0.0))
          throw std::runtime_error("bridging: a row sum of A is not "
                                   "positive");
      }
      d.lambda     = Eigen::VectorXd::Zero(n_c);
      d.lambda_old = d.lambda;
      d.mu         = d.lambda;
    }

    BridgingDomain::~BridgingDomain()                          = default;
    BridgingDomain::BridgingDomain(BridgingDomain &&) noexcept = default;

    std::size_t
    BridgingDomain::n_constraints() const
    {
      return impl->dofs.size();
    }

    std::array<double, 2>
    BridgingDomain::correct(double      *v_lattice,
                            double      *v_fe,
                            const double force_per_impulse)
    {
      Impl &d = *impl;
      if (d.dofs.empty())
        return {{0.0, 0.0}};
      d.residual(v_lattice, v_fe);
      d.mu = d.solve(d.r);
      if (force_per_impulse > 0.0)
        d.lambda = d.mu * force_per_impulse;

      // Kinetic energy change of an impulse J on a DOF:
      // dK = J (v_before + v_after) / 2.
      double removed_lattice = 0.0, removed_fe = 0.0;
      double largest = 0.0;
      for (std::size_t i = 0; i < d.dofs.size(); ++i)
      {
        double      &v  = v_lattice[d.dofs[i]];
        const double dv = d.lattice_inverse_mass[i] * d.mu[i];
        removed_lattice += 0.5 * d.mu[i] * (2.0 * v - dv);
        v -= dv;
        largest = std::max(largest, std::abs(dv));
      }
      d.impulse = d.N.transpose() * d.mu;
      for (const Eigen::Index j : d.fe_dofs)
      {
        const double dv = d.fe_inverse_mass[j] * d.impulse[j];
        removed_fe -= 0.5 * d.impulse[j] * (2.0 * v_fe[j] + dv);
        v_fe[j] += dv;
      }
      d.last_correction = largest;
      return {{removed_lattice, removed_fe}};
    }

    void
    BridgingDomain::set_from_forces(const double *f_lattice, const double *f_fe)
    {
      Impl &d = *impl;
      if (d.dofs.empty())
        return;
      Eigen::VectorXd a_fe(d.N.cols());
      for (Eigen::Index j = 0; j < a_fe.size(); ++j)
        a_fe[j] = d.fe_inverse_mass[j] * f_fe[j];
      Eigen::VectorXd b = -(d.N * a_fe);
      for (std::size_t i = 0; i < d.dofs.size(); ++i)
        b[i] += d.lattice_inverse_mass[i] * f_lattice[d.dofs[i]];
      d.lambda = d.solve(b);
    }

    void
    BridgingDomain::add_constraint_forces(double *f_lattice, double *f_fe) const
    {
      const Impl &d = *impl;
      if (d.dofs.empty())
        return;
      for (std::size_t i = 0; i < d.dofs.size(); ++i)
        f_lattice[d.dofs[i]] -= d.lambda[i];
      const Eigen::VectorXd g = d.N.transpose() * d.lambda;
      for (const Eigen::Index j : d.fe_dofs)
        f_fe[j] += g[j];
    }

    double
    BridgingDomain::constraint_work(const double *x_lattice, const double *x_fe)
    {
      Impl &d = *impl;
      if (d.dofs.empty())
        return 0.0;
      double work = 0.0;
      if (d.started)
      {
        // (g_old + g) . (x - x_old) / 2
        Eigen::VectorXd xl(d.dofs.size());
        for (std::size_t i = 0; i < d.dofs.size(); ++i)
          xl[i] = x_lattice[d.dofs[i]];
        const Eigen::Map<const Eigen::VectorXd> xf(x_fe, d.N.cols());
        const Eigen::VectorXd                   dl = xl - d.x_lattice_old;
        const Eigen::VectorXd                   df = d.N * (xf - d.x_fe_old);
        const Eigen::VectorXd g = 0.5 * (d.lambda + d.lambda_old);
        work                    = g.dot(df) - g.dot(dl);
      }
      d.x_lattice_old.resize(d.dofs.size());
      for (std::size_t i = 0; i < d.dofs.size(); ++i)
        d.x_lattice_old[i] = x_lattice[d.dofs[i]];
      d.x_fe_old   = Eigen::Map<const Eigen::VectorXd>(x_fe, d.N.cols());
      d.lambda_old = d.lambda;
      d.started    = true;
      return work;
    }

    double
    BridgingDomain::max_residual(const double *v_lattice,
                                 const double *v_fe) const
    {
      if (impl->dofs.empty())
        return 0.0;
      impl->residual(v_lattice, v_fe);
      return impl->r.cwiseAbs().maxCoeff();
    }

    double
    BridgingDomain::last_lattice_correction() const
    {
      return impl->last_correction;
    }
  } // namespace coupling
} // namespace ldemfem
