// Tests of the elastic far field (MODEL.md section 6) on its own.
// Expected numbers:
// - lumped mass: the total is rho V (and rho V / 2 for the linear weight
//   w = (y - y_b)/(y_t - y_b), integrated exactly by the Gauss rule);
// - patch test: an affine displacement u = G x is in the FE space, so the
//   element forces vanish at interior nodes, and the first moment of the
//   boundary forces, -sum_I f_I x_I^T / V, is the stress C : eps with the
//   lattice's cubic tensor C11 = lambda + 2 mu, C12 = C44 = lambda
//   (lattice::effective_cubic_stiffness, MODEL.md section 1);
// - static stiffness of a bar in uniaxial plane strain (rollers on the
//   sides, z restrained): k = C11 W T / H exactly (the solution is affine);
// - the lowest axial frequency of a fixed-free rod in uniaxial strain,
//   omega_1 = pi c / (2 H) with c = sqrt(C11 / rho); the lumped Q1 error is
//   about (k h)^2 / 24 = 3e-4 for 20 cells;
// - the Gershgorin bound is above the largest eigenvalue of M^-1 K (dense
//   eigensolver).
#include <ldemfem/fe/elastic_far_field.h>
#include <ldemfem/lattice/lattice.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <gtest/gtest.h>

#include "mpi_environment.h"

#include <cmath>
#include <map>
#include <memory>
#include <random>

using namespace ldemfem;
using fe::ElasticFarField;
using fe::FarFieldSettings;
using time_integration::DofKind;

namespace
{
  constexpr double E = 75e9, rho = 2700, L = 0.005;

  /// A box 4 L wide, one L thick, 14 L high with a fine band in the middle
  /// and graded cells around it.
  FarFieldSettings
  box(const unsigned int degree, const double nu)
  {
    FarFieldSettings s;
    s.width          = 4 * L;
    s.thickness      = L;
    s.y_bottom       = 0.0;
    s.y_top          = 14 * L;
    s.cell_size      = L;
    s.fine_bottom    = 5 * L;
    s.fine_top       = 8 * L;
    s.growth         = 1.5;
    s.degree         = degree;
    s.youngs_modulus = E;
    s.poissons_ratio = nu;
    s.density        = rho;
    return s;
  }

  Eigen::SparseMatrix<double>
  to_eigen(const ElasticFarField &f)
  {
    const auto                         &owned = f.locally_owned_dofs();
    std::vector<Eigen::Triplet<double>> t;
    std::vector<std::size_t>            columns;
    std::vector<double>                 values;
    for (std::size_t i = 0; i < owned.n_elements(); ++i)
    {
      f.stiffness_row(i, columns, values);
      for (std::size_t j = 0; j < columns.size(); ++j)
        t.emplace_back(i, columns[j], values[j]);
    }
    Eigen::SparseMatrix<double> K(owned.n_elements(), owned.n_elements());
    K.setFromTriplets(t.begin(), t.end());
    return K;
  }

  /// Static displacement: driven DOFs at @p u, fixed at 0, free in
  /// equilibrium.
  Eigen::VectorXd
  static_solution(const ElasticFarField &f, const double u)
  {
    const Eigen::SparseMatrix<double> K = to_eigen(f);
    const std::size_t                 n = K.rows();
    std::vector<long>                 index(n, -1);
    long                              n_free = 0;
    Eigen::VectorXd                   full   = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < n; ++i)
      if (f.dof_kind(i) == DofKind::free)
        index[i] = n_free++;
      else if (f.dof_kind(i) == DofKind::driven)
        full[i] = u;
    std::vector<Eigen::Triplet<double>> t;
    Eigen::VectorXd                     rhs = Eigen::VectorXd::Zero(n_free);
    for (int c = 0; c < K.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
        if (index[it.row()] >= 0)
        {
          if (index[it.col()] >= 0)
            t.emplace_back(index[it.row()], index[it.col()], it.value());
          else
            rhs[index[it.row()]] -= it.value() * full[it.col()];
        }
    Eigen::SparseMatrix<double> A(n_free, n_free);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    const Eigen::VectorXd                              x = solver.solve(rhs);
    for (std::size_t i = 0; i < n; ++i)
      if (index[i] >= 0)
        full[i] = x[index[i]];
    return full;
  }

  std::vector<dealii::Point<3>>
  support_points(const ElasticFarField &f)
  {
    std::map<dealii::types::global_dof_index, dealii::Point<3>> map;
    dealii::DoFTools::map_dofs_to_support_points(f.mapping(),
                                                 f.dof_handler(),
                                                 map);
    std::vector<dealii::Point<3>> points(f.locally_owned_dofs().n_elements());
    for (const auto &[g, p] : map)
      if (f.locally_owned_dofs().is_element(g))
        points[f.locally_owned_dofs().index_within_set(g)] = p;
    return points;
  }

  const fe::VectorField zero = [](const std::array<double, 3> &) {
    return std::array<double, 3>{{0, 0, 0}};
  };
} // namespace

class FarFieldDegree : public ::testing::TestWithParam<unsigned int>
{
};

TEST_P(FarFieldDegree, LumpedMassIsPositiveAndSumsToRhoV)
{
  FarFieldSettings s = box(GetParam(), 0.25);
  s.plane_strain     = false;
  for (const bool weighted : {false, true})
  {
    if (weighted)
      s.weight = [&](const double y)
      { return (y - s.y_bottom) / (s.y_top - s.y_bottom); };
    const ElasticFarField f(s);
    std::array<double, 3> total{{0, 0, 0}};
    double                smallest = 1e300;
    for (std::size_t i = 0; i < f.inverse_mass.size(); ++i)
    {
      total[f.dof_component(i)] += f.mass.begin()[i];
      smallest = std::min(smallest, f.mass.begin()[i]);
    }
    const double V = s.width * s.thickness * (s.y_top - s.y_bottom);
    for (unsigned int d = 0; d < 3; ++d)
      EXPECT_NEAR(total[d], (weighted ? 0.5 : 1.0) * rho * V, 1e-12 * rho * V)
        << "component " << d << (weighted ? " weighted" : "");
    EXPECT_GT(smallest, 0.0);
    std::printf("degree %u %s: %u cells, %u dofs, sum m = %.12g (rho V = "
                "%.12g), smallest m = %.3g kg\n",
                GetParam(),
                weighted ? "weighted" : "plain",
                f.n_cells(),
                unsigned(f.n_dofs()),
                total[1],
                (weighted ? 0.5 : 1.0) * rho * V,
                smallest);
  }
}

TEST_P(FarFieldDegree, PatchTestAffineDisplacement)
{
  for (const double nu : {0.25, 0.2})
  {
    FarFieldSettings s = box(GetParam(), nu);
    s.plane_strain     = false; // every component free
    s.thickness        = 3 * L; // so that there are interior nodes
    ElasticFarField f(s);
    // u = G x with a general (non-symmetric) gradient.
    const double G[3][3] = {{1.0e-4, 2.0e-4, -0.5e-4},
                            {-1.0e-4, 3.0e-4, 0.7e-4},
                            {0.3e-4, -0.8e-4, -2.0e-4}};
    f.set_state(
      [&](const std::array<double, 3> &x)
      {
        std::array<double, 3> u{{0, 0, 0}};
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            u[i] += G[i][j] * x[j];
        return u;
      },
      zero,
      0.0);
    const std::vector<dealii::Point<3>> x   = support_points(f);
    const double                        tol = 1e-9 * L;
    const double  force_scale               = E * 3e-4 * L * L; // E eps h^2
    double        interior = 0, boundary = 0;
    double        moment[3][3] = {};
    const double *force        = f.force.begin();
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      const bool on_boundary = x[i][0] < tol || x[i][0] > s.width - tol
                               || x[i][1] < tol || x[i][1] > s.y_top - tol
                               || x[i][2] < tol || x[i][2] > s.thickness - tol;
      (on_boundary ? boundary : interior)
        = std::max(on_boundary ? boundary : interior, std::abs(force[i]));
      for (unsigned int j = 0; j < 3; ++j)
        moment[f.dof_component(i)][j] -= force[i] * x[i][j];
    }
    EXPECT_LT(interior, 1e-9 * force_scale) << "nu " << nu;
    EXPECT_GT(boundary, 1e-2 * force_scale);

    const std::array<double, 3> c = lattice::effective_cubic_stiffness(nu);
    double                      eps[3][3];
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        eps[i][j] = 0.5 * (G[i][j] + G[j][i]);
    const double V = s.width * s.thickness * (s.y_top - s.y_bottom);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
      {
        double sigma = 0;
        if (i == j)
          for (unsigned int k = 0; k < 3; ++k)
            sigma += E * (k == i ? c[0] : c[1]) * eps[k][k];
        else
          sigma = 2.0 * E * c[2] * eps[i][j];
        EXPECT_NEAR(moment[i][j] / V, sigma, 1e-10 * E * 3e-4)
          << "sigma_" << i << j << " nu " << nu;
      }
    std::printf("degree %u nu %.2f: largest force at interior nodes "
                "%.3g N (scale E eps h^2 = %.3g N)\n",
                GetParam(),
                nu,
                interior,
                force_scale);
  }
}

TEST_P(FarFieldDegree, StaticStiffnessOfABarInUniaxialPlaneStrain)
{
  const double     nu = 0.2;
  FarFieldSettings s  = box(GetParam(), nu);
  s.lateral_rollers   = true;
  s.bottom            = fe::FaceLoad::fixed;
  s.top               = fe::FaceLoad::driven;
  ElasticFarField f(s);
  const double    u = 1e-6;
  const auto      x = static_solution(f, u);
  f.set_state(zero, zero, u);
  std::copy(x.data(), x.data() + x.size(), f.displacement.begin());
  f.update_forces();
  const double H         = s.y_top - s.y_bottom;
  const double C11       = E * lattice::effective_cubic_stiffness(nu)[0];
  const double expected  = C11 * s.width * s.thickness / H;
  const double reaction  = f.face_force(fe::Face::bottom, 1);
  const double grip_pull = f.face_force(fe::Face::top, 1);
  EXPECT_NEAR(reaction / u, expected, 1e-10 * expected);
  EXPECT_NEAR(-grip_pull / u, expected, 1e-10 * expected);
  std::printf("degree %u: k = %.10g N/m, C11 W T / H = %.10g N/m\n",
              GetParam(),
              reaction / u,
              expected);
}

TEST_P(FarFieldDegree, GershgorinBoundsTheLargestFrequency)
{
  FarFieldSettings s = box(GetParam(), 0.25);
  s.bottom           = fe::FaceLoad::fixed;
  const ElasticFarField f(s);
  const double          bound = f.max_frequency_bound();
  // The largest eigenvalue of M^-1/2 K M^-1/2 over the free DOFs, by a
  // dense symmetric eigensolver (the mesh is small).
  const Eigen::SparseMatrix<double> K = to_eigen(f);
  std::vector<Eigen::Index>         free;
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    if (f.inverse_mass[i] > 0)
      free.push_back(i);
  Eigen::MatrixXd       D(free.size(), free.size());
  const Eigen::MatrixXd Kd(K);
  for (std::size_t i = 0; i < free.size(); ++i)
    for (std::size_t j = 0; j < free.size(); ++j)
      D(i, j) = Kd(free[i], free[j])
                * std::sqrt(f.inverse_mass[free[i]] * f.inverse_mass[free[j]]);
  const double lambda
    = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D, Eigen::EigenvaluesOnly)
        .eigenvalues()
        .maxCoeff();
  const double omega = std::sqrt(lambda);
  EXPECT_GE(f.gershgorin_frequency_bound(), omega);
  EXPECT_GE(f.element_frequency_bound(), omega);
  EXPECT_GE(bound, omega);
  EXPECT_LT(bound, 1.3 * omega);
  std::printf("degree %u: Gershgorin %.4g rad/s, element bound %.4g rad/s\n",
              GetParam(),
              f.gershgorin_frequency_bound(),
              f.element_frequency_bound());
  std::printf("degree %u: bound %.4g rad/s, largest eigenvalue %.4g rad/s, "
              "ratio %.3f, stable step 2/omega = %.4g s = %.3f L/c_p\n",
              GetParam(),
              bound,
              omega,
              bound / omega,
              2.0 / bound,
              2.0 / bound / (L / std::sqrt(1.2 * E / rho)));
}

TEST_P(FarFieldDegree, LowestAxialFrequencyOfAFixedFreeRod)
{
  const double     nu = 0.25;
  FarFieldSettings s  = box(GetParam(), nu);
  s.width             = 2 * L;
  s.y_top             = 20 * L;
  s.fine_bottom       = 0;
  s.fine_top          = 20 * L;
  s.lateral_rollers   = true;
  s.bottom            = fe::FaceLoad::fixed;
  ElasticFarField f(s);
  const double    H = s.y_top;
  const double    c
    = std::sqrt(E * lattice::effective_cubic_stiffness(nu)[0] / rho);
  const double w1 = M_PI * c / (2 * H);
  const double a  = 1e-6;
  f.set_state(
    [&](const std::array<double, 3> &x) {
      return std::array<double, 3>{{0, a * std::sin(M_PI * x[1] / (2 * H)), 0}};
    },
    zero,
    0.0);
  const double dt = 0.5 * 2.0 / f.max_frequency_bound();
  f.set_time_step(dt, 0.0);
  const auto  &top = f.face_dof_indices(fe::Face::top, 1);
  auto         tip = [&] { return f.displacement.begin()[top[0]]; };
  const double e0  = f.energies().elastic;
  // Times of the downward zero crossings of the tip: one period apart.
  std::vector<double> crossings;
  double              previous = tip(), max_error = 0;
  for (int n = 1; crossings.size() < 3; ++n)
  {
    f.step(0.0);
    const double now = tip();
    if (previous > 0 && now <= 0)
      crossings.push_back(f.time() - dt * now / (now - previous));
    previous     = now;
    const auto e = f.energies();
    max_error    = std::max(max_error, std::abs(e.elastic + e.kinetic - e0));
    ASSERT_LT(n, 100000);
  }
  const double period = 0.5 * (crossings[2] - crossings[0]);
  const double w_h    = 2 * M_PI / period;
  EXPECT_NEAR(w_h / w1, 1.0, 2e-3);
  EXPECT_LT(max_error, 1e-3 * e0);
  std::printf("degree %u: omega_1 = %.6g rad/s (closed form %.6g, ratio "
              "%.6f), energy drift %.2e\n",
              GetParam(),
              w_h,
              w1,
              w_h / w1,
              max_error / e0);
}

INSTANTIATE_TEST_SUITE_P(Q,
                         FarFieldDegree,
                         ::testing::Values(1u, 2u),
                         [](const auto &info)
                         { return "Q" + std::to_string(info.param); });
