#include <ldemfem/coupling/bridging_domain.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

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
      /// \f$1/m\f$ and m of those lattice DOFs.
      Eigen::VectorXd lattice_inverse_mass, lattice_mass;
      /// The FE DOFs with a nonzero column of N, and \f$1/m\f$ on them (0
      /// where not free).
      std::vector<std::size_t> fe_dofs;
      Eigen::VectorXd          fe_inverse_mass;
      /// N on the active rows and the columns fe_dofs (compressed rows).
      SparseMatrix     N;
      ConstraintSolver solver;
      /// Exact solve: true if through the FE side (Woodbury), false if by
      /// the LDL^T of A itself.
      bool fe_side = false;
      /// Woodbury: the index among the free columns of each column of N, or
      /// -1.
      std::vector<long>                                  free_index;
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
      Eigen::VectorXd                                    row_sum;
      /// Current and previous constraint forces \f$\lambda\f$ [N] and their
      /// FE side \f$N^T \lambda\f$.
      Eigen::VectorXd lambda, lambda_old, fe_force, fe_force_old;
      /// Positions at the last constraint_work() call.
      Eigen::VectorXd x_lattice_old, x_fe_old;
      bool            started = false;
      Eigen::VectorXd r, mu, impulse, w_r, small, solved, solution;
      double          last_correction = 0.0;

      /// r = v_lat - N v_fe on the active rows.
      void
      residual(const double *v_lattice, const double *v_fe)
      {
        const int    *start = N.outerIndexPtr();
        const int    *col   = N.innerIndexPtr();
        const double *value = N.valuePtr();
        r.resize(dofs.size());
        for (std::size_t i = 0; i < dofs.size(); ++i)
        {
          double s = v_lattice[dofs[i]];
          for (int k = start[i]; k < start[i + 1]; ++k)
            s -= value[k] * v_fe[fe_dofs[col[k]]];
          r[i] = s;
        }
      }

      /// \f$N^T x\f$ on the columns of N.
      void
      transpose_product(const Eigen::VectorXd &x, Eigen::VectorXd &y) const
      {
        const int    *start = N.outerIndexPtr();
        const int    *col   = N.innerIndexPtr();
        const double *value = N.valuePtr();
        y.setZero(fe_dofs.size());
        for (std::size_t i = 0; i < dofs.size(); ++i)
          for (int k = start[i]; k < start[i + 1]; ++k)
            y[col[k]] += value[k] * x[i];
      }

      /// \f$A^{-1} b\f$ (exact) or b over the row sums of A (lumped). The
      /// exact solve goes through the smaller side: with
      /// \f$W = M_{lat}\f$ and \f$B = M_{fe} + N^T W N\f$ (free FE columns
      /// only), \f$A^{-1} = W - W N B^{-1} N^T W\f$ (Woodbury), which needs
      /// a factorisation of B, of the size of the free FE DOFs in the
      /// overlap rather than of the bridged lattice DOFs.
      void
      solve(const Eigen::VectorXd &b, Eigen::VectorXd &x)
      {
        if (solver == ConstraintSolver::lumped)
          x = b.cwiseQuotient(row_sum);
        else if (!fe_side)
          x = ldlt.solve(b);
        else
        {
          const int    *start = N.outerIndexPtr();
          const int    *col   = N.innerIndexPtr();
          const double *value = N.valuePtr();
          w_r                 = lattice_mass.cwiseProduct(b);
          small.setZero(ldlt.rows());
          for (std::size_t i = 0; i < dofs.size(); ++i)
            for (int k = start[i]; k < start[i + 1]; ++k)
              if (free_index[col[k]] >= 0)
                small[free_index[col[k]]] += value[k] * w_r[i];
          solved = ldlt.solve(small);
          x.resize(dofs.size());
          for (std::size_t i = 0; i < dofs.size(); ++i)
          {
            double s = 0.0;
            for (int k = start[i]; k < start[i + 1]; ++k)
              if (free_index[col[k]] >= 0)
                s += value[k] * solved[free_index[col[k]]];
            x[i] = w_r[i] - lattice_mass[i] * s;
          }
        }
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
      d.lattice_mass = d.lattice_inverse_mass.cwiseInverse();

      // The columns of N that are used, numbered compactly.
      std::vector<long> column(n_fe, -1);
      for (const MatrixEntry &e : interpolation)
      {
        if (e.row >= lattice_dofs.size() || e.column >= n_fe)
          throw std::invalid_argument("bridging: entry of N out of range");
        if (active[e.row] >= 0)
          column[e.column] = 0;
      }
      long n_free = 0;
      for (std::size_t j = 0; j < n_fe; ++j)
        if (column[j] >= 0)
        {
          column[j] = static_cast<long>(d.fe_dofs.size());
          d.fe_dofs.push_back(j);
          d.free_index.push_back(fe_inverse_mass[j] > 0.0 ? n_free++ : -1);
        }
      const std::size_t n_columns = d.fe_dofs.size();
      d.fe_inverse_mass.resize(n_columns);
      for (std::size_t k = 0; k < n_columns; ++k)
        d.fe_inverse_mass[k] = fe_inverse_mass[d.fe_dofs[k]];

      std::vector<Eigen::Triplet<double>> t, t_free;
      t.reserve(interpolation.size());
      for (const MatrixEntry &e : interpolation)
        if (active[e.row] >= 0)
        {
          t.emplace_back(active[e.row], column[e.column], e.value);
          if (d.free_index[column[e.column]] >= 0)
            t_free.emplace_back(active[e.row],
                                d.free_index[column[e.column]],
                                e.value);
        }
      d.N.resize(n_c, n_columns);
      d.N.setFromTriplets(t.begin(), t.end());
      d.N.makeCompressed();

      // A = N M_fe^-1 N^T + M_lat^-1.
      Eigen::SparseMatrix<double> A
        = d.N * d.fe_inverse_mass.asDiagonal() * d.N.transpose();
      for (std::size_t i = 0; i < n_c; ++i)
        A.coeffRef(i, i) += d.lattice_inverse_mass[i];
      if (solver == ConstraintSolver::exact)
      {
        d.fe_side = n_free > 0 && static_cast<std::size_t>(n_free) < n_c;
        if (d.fe_side)
        {
          // B = M_fe + N^T M_lat N on the free columns.
          Eigen::SparseMatrix<double> N_free(n_c, n_free);
          N_free.setFromTriplets(t_free.begin(), t_free.end());
          Eigen::SparseMatrix<double> B
            = Eigen::SparseMatrix<double>(N_free.transpose()
                                          * d.lattice_mass.asDiagonal())
              * N_free;
          for (std::size_t k = 0; k < n_columns; ++k)
            if (d.free_index[k] >= 0)
              B.coeffRef(d.free_index[k], d.free_index[k])
                += 1.0 / d.fe_inverse_mass[k];
          d.ldlt.compute(B);
        }
        else
          d.ldlt.compute(A);
        if (d.ldlt.info() != Eigen::Success)
          throw std::runtime_error("bridging: factorisation failed");
      }
      else
      {
        d.row_sum = A * Eigen::VectorXd::Ones(n_c);
        if (n_c > 0 && !(d.row_sum.minCoeff() > 0.0))
          throw std::runtime_error("bridging: a row sum of A is not "
                                   "positive");
      }
      d.lambda       = Eigen::VectorXd::Zero(n_c);
      d.lambda_old   = d.lambda;
      d.mu           = d.lambda;
      d.fe_force     = Eigen::VectorXd::Zero(n_columns);
      d.fe_force_old = d.fe_force;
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
      multipliers(v_lattice, v_fe, d.mu.data());
      return apply(d.mu.data(), v_lattice, v_fe, force_per_impulse);
    }

    void
    BridgingDomain::multipliers(const double *v_lattice,
                                const double *v_fe,
                                double       *mu)
    {
      Impl &d = *impl;
      if (d.dofs.empty())
        return;
      d.residual(v_lattice, v_fe);
      d.solve(d.r, d.solution);
      std::copy(d.solution.data(), d.solution.data() + d.dofs.size(), mu);
    }

    std::array<double, 2>
    BridgingDomain::apply(const double *mu,
                          double       *v_lattice,
                          double       *v_fe,
                          const double  force_per_impulse)
    {
      Impl &d = *impl;
      if (d.dofs.empty())
        return {{0.0, 0.0}};
      if (mu != d.mu.data())
        std::copy(mu, mu + d.dofs.size(), d.mu.data());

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
      d.transpose_product(d.mu, d.impulse);
      for (std::size_t k = 0; k < d.fe_dofs.size(); ++k)
      {
        double      &v  = v_fe[d.fe_dofs[k]];
        const double dv = d.fe_inverse_mass[k] * d.impulse[k];
        removed_fe -= 0.5 * d.impulse[k] * (2.0 * v + dv);
        v += dv;
      }
      if (force_per_impulse > 0.0)
      {
        d.lambda   = d.mu * force_per_impulse;
        d.fe_force = d.impulse * force_per_impulse;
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
      // b = M_lat^-1 f_lat - N M_fe^-1 f_fe.
      const int      *start = d.N.outerIndexPtr();
      const int      *col   = d.N.innerIndexPtr();
      const double   *value = d.N.valuePtr();
      Eigen::VectorXd b(d.dofs.size());
      for (std::size_t i = 0; i < d.dofs.size(); ++i)
      {
        double s = d.lattice_inverse_mass[i] * f_lattice[d.dofs[i]];
        for (int k = start[i]; k < start[i + 1]; ++k)
          s -= value[k] * d.fe_inverse_mass[col[k]] * f_fe[d.fe_dofs[col[k]]];
        b[i] = s;
      }
      d.solve(b, d.lambda);
      d.transpose_product(d.lambda, d.fe_force);
    }

    void
    BridgingDomain::add_constraint_forces(double *f_lattice, double *f_fe) const
    {
      const Impl &d = *impl;
      for (std::size_t i = 0; i < d.dofs.size(); ++i)
        f_lattice[d.dofs[i]] -= d.lambda[i];
      for (std::size_t k = 0; k < d.fe_dofs.size(); ++k)
        f_fe[d.fe_dofs[k]] += d.fe_force[k];
    }

    double
    BridgingDomain::constraint_work(const double *x_lattice, const double *x_fe)
    {
      Impl &d = *impl;
      if (d.dofs.empty())
        return 0.0;
      // (g_old + g) . (x - x_old) / 2 with g = (-lambda, N^T lambda).
      const std::size_t n_c = d.dofs.size(), n_f = d.fe_dofs.size();
      if (!d.started)
      {
        d.x_lattice_old.resize(n_c);
        d.x_fe_old.resize(n_f);
      }
      double work = 0.0;
      for (std::size_t i = 0; i < n_c; ++i)
      {
        const double x = x_lattice[d.dofs[i]];
        work
          -= 0.5 * (d.lambda[i] + d.lambda_old[i]) * (x - d.x_lattice_old[i]);
        d.x_lattice_old[i] = x;
      }
      for (std::size_t k = 0; k < n_f; ++k)
      {
        const double x = x_fe[d.fe_dofs[k]];
        work += 0.5 * (d.fe_force[k] + d.fe_force_old[k]) * (x - d.x_fe_old[k]);
        d.x_fe_old[k] = x;
      }
      d.lambda_old   = d.lambda;
      d.fe_force_old = d.fe_force;
      const bool was = d.started;
      d.started      = true;
      return was ? work : 0.0;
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

    std::vector<double>
    BridgingDomain::state() const
    {
      const Impl         &d = *impl;
      std::vector<double> s{d.started ? 1.0 : 0.0, d.last_correction};
      // A vector not yet set (no correction, no constraint_work()) as zeros.
      const auto add = [&](const Eigen::VectorXd &x, const std::size_t n)
      {
        for (std::size_t i = 0; i < n; ++i)
          s.push_back(static_cast<std::size_t>(x.size()) == n ? x[i] : 0.0);
      };
      const std::size_t n_c = d.dofs.size(), n_f = d.fe_dofs.size();
      add(d.lambda, n_c);
      add(d.lambda_old, n_c);
      add(d.fe_force, n_f);
      add(d.fe_force_old, n_f);
      add(d.x_lattice_old, n_c);
      add(d.x_fe_old, n_f);
      return s;
    }

    void
    BridgingDomain::set_state(const std::vector<double> &s)
    {
      Impl             &d   = *impl;
      const std::size_t n_c = d.dofs.size(), n_f = d.fe_dofs.size();
      if (s.size() != 2 + 3 * (n_c + n_f))
        throw std::invalid_argument(
          "bridging domain state of " + std::to_string(s.size())
          + " values, expected " + std::to_string(2 + 3 * (n_c + n_f)));
      d.started         = s[0] != 0.0;
      d.last_correction = s[1];
      std::size_t next  = 2;
      const auto  take  = [&](Eigen::VectorXd &x, const std::size_t n)
      {
        x = Eigen::Map<const Eigen::VectorXd>(s.data() + next, n);
        next += n;
      };
      take(d.lambda, n_c);
      take(d.lambda_old, n_c);
      take(d.fe_force, n_f);
      take(d.fe_force_old, n_f);
      take(d.x_lattice_old, n_c);
      take(d.x_fe_old, n_f);
    }
  } // namespace coupling
} // namespace ldemfem
