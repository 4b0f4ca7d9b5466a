// Test support: the linear (small-strain) stiffness matrix of a lattice and
// a static solve with Eigen, as an independent reference for the explicit
// dynamics. Only for tests.
#ifndef ldemfem_tests_static_lattice_h
#define ldemfem_tests_static_lattice_h

#include <ldemfem/lattice/lattice.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <random>
#include <vector>

namespace ldemfem_test
{
  using namespace ldemfem;

  /// K = sum_b k_b (n n^T) on the blocks of its two nodes (reference
  /// config), with the bar stiffnesses @p k [N/m].
  inline Eigen::SparseMatrix<double>
  stiffness_matrix(const lattice::Lattice &lat, const std::vector<double> &k)
  {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(36 * lat.n_bars());
    for (std::size_t b = 0; b < lat.n_bars(); ++b)
    {
      const std::size_t a = lat.bar_nodes[2 * b], c = lat.bar_nodes[2 * b + 1];
      double            n[3];
      for (int d = 0; d < 3; ++d)
        n[d] = (lat.reference_position[3 * c + d]
                - lat.reference_position[3 * a + d])
               / lat.rest_length(b);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
        {
          const double v = k[b] * n[i] * n[j];
          t.emplace_back(3 * a + i, 3 * a + j, v);
          t.emplace_back(3 * c + i, 3 * c + j, v);
          t.emplace_back(3 * a + i, 3 * c + j, -v);
          t.emplace_back(3 * c + i, 3 * a + j, -v);
        }
    }
    Eigen::SparseMatrix<double> K(lat.n_dofs(), lat.n_dofs());
    K.setFromTriplets(t.begin(), t.end());
    return K;
  }

  /// The same with k_b = E A_b / l_b.
  inline Eigen::SparseMatrix<double>
  stiffness_matrix(const lattice::Lattice &lat, const double youngs_modulus)
  {
    std::vector<double> k(lat.n_bars());
    for (std::size_t b = 0; b < lat.n_bars(); ++b)
      k[b] = youngs_modulus * lat.area[b] / lat.rest_length(b);
    return stiffness_matrix(lat, k);
  }

  /// Static solution: driven DOFs displaced by @p u, fixed DOFs 0, the free
  /// ones in equilibrium, following DOFs equal to their leaders. Returns the
  /// full displacement vector.
  inline Eigen::VectorXd
  static_solution(const lattice::Lattice                  &lat,
                  const time_integration::LatticeDynamics &dyn,
                  const double                             youngs_modulus,
                  const double                             u)
  {
    const Eigen::SparseMatrix<double> K = stiffness_matrix(lat, youngs_modulus);
    const std::size_t                 n = lat.n_dofs();
    std::vector<int>                  free_index(n, -1);
    int                               n_free = 0;
    Eigen::VectorXd                   full   = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      if (dyn.dof_kind(i) == time_integration::DofKind::free)
        free_index[i] = n_free++;
      else if (dyn.dof_kind(i) == time_integration::DofKind::driven)
        full[i] = u;
    }
    // A DOF that follows another is that DOF: its rows and columns add to
    // the leader's (T^T K T with u = T q).
    for (std::size_t i = 0; i < n; ++i)
      if (dyn.dof_kind(i) == time_integration::DofKind::follows)
      {
        const std::size_t leader = dyn.leader_of(i);
        free_index[i]            = free_index[leader];
        full[i]                  = full[leader];
      }
    std::vector<Eigen::Triplet<double>> t;
    Eigen::VectorXd                     rhs = Eigen::VectorXd::Zero(n_free);
    for (int col = 0; col < K.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it)
      {
        const int r = free_index[it.row()];
        if (r < 0)
          continue;
        const int c = free_index[it.col()];
        if (c >= 0)
          t.emplace_back(r, c, it.value());
        else
          rhs[r] -= it.value() * full[it.col()];
      }
    Eigen::SparseMatrix<double> Kff(n_free, n_free);
    Kff.setFromTriplets(t.begin(), t.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(Kff);
    const Eigen::VectorXd                              x = solver.solve(rhs);
    for (std::size_t i = 0; i < n; ++i)
      if (free_index[i] >= 0)
        full[i] = x[free_index[i]];
    return full;
  }

  /// Largest eigenvalue of M^{-1} K restricted to the free DOFs, by power
  /// iteration (an estimate independent of the Gershgorin bound) [rad^2/s^2].
  inline double
  largest_omega_squared(const lattice::Lattice                  &lat,
                        const time_integration::LatticeDynamics &dyn,
                        const double                             youngs_modulus,
                        const int iterations = 3000)
  {
    const Eigen::SparseMatrix<double> K = stiffness_matrix(lat, youngs_modulus);
    const std::size_t                 n = lat.n_dofs();
    // Symmetric form: M^{-1/2} K M^{-1/2} on the free DOFs.
    Eigen::VectorXd                        s(n), x(n);
    std::mt19937_64                        rng(7);
    std::uniform_real_distribution<double> uni(-1, 1);
    for (std::size_t i = 0; i < n; ++i)
    {
      const bool free = dyn.dof_kind(i) == time_integration::DofKind::free;
      s[i]            = free ? 1.0 / std::sqrt(lat.mass[i / 3]) : 0.0;
      x[i]            = free ? uni(rng) : 0.0;
    }
    double lambda = 0;
    for (int it = 0; it < iterations; ++it)
    {
      x.normalize();
      Eigen::VectorXd y = s.cwiseProduct(K * s.cwiseProduct(x));
      lambda            = x.dot(y);
      x                 = y;
    }
    return lambda;
  }
} // namespace ldemfem_test

#endif
