// Tests of the elastic far field (doc/model.md §8) on its own.
// Expected numbers:
// - lumped mass: the total is rho V (and rho V / 2 for the linear weight
//   w = (y - y_b)/(y_t - y_b), integrated exactly by the Gauss rule);
// - patch test: an affine displacement u = G x is in the FE space, so the
//   element forces vanish at interior nodes, and the first moment of the
//   boundary forces, -sum_I f_I x_I^T / V, is the stress C : eps with the
//   lattice's cubic tensor C11 = lambda + 2 mu, C12 = C44 = lambda
//   (lattice::effective_cubic_stiffness, doc/model.md §1);
// - static stiffness of a bar in uniaxial plane strain (rollers on the
//   sides, z restrained): k = C11 W T / H exactly (the solution is affine);
// - the lowest axial frequency of a fixed-free rod in uniaxial strain,
//   omega_1 = pi c / (2 H) with c = sqrt(C11 / rho); the lumped Q1 error is
//   about (k h)^2 / 24 = 3e-4 for 20 cells;
// - the Gershgorin bound is above the largest eigenvalue of M^-1 K (dense
//   eigensolver).
// The 2D plane-strain far field (ElasticFarField<2>, graded quadtree with
// hanging nodes) must pass the same checks to the same tolerances, with
// masses and forces per unit thickness times T: the lumped mass condensed
// onto the unconstrained DOFs still sums to rho V (C^T m keeps the total
// because the hanging-node weights sum to one) and is positive; an affine
// field is in the conforming space, so the condensed forces vanish at every
// interior unconstrained DOF and their first moment is the plane part of
// C : eps; the uniaxial bar is exact; the frequency bounds stay above the
// largest eigenvalue; and the mesh is what the issue asks for: cells of one
// module over the fine band, coarse in x and y away from it.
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
using ElasticFarField = fe::ElasticFarField<3>;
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
  to_eigen(const fe::FarField &f)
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
  static_solution(const fe::FarField &f, const double u)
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

  /**
   * A bar in uniaxial plane strain (rollers on the sides, bottom fixed, top
   * driven): the static reaction at both ends is C11 W T / H to 1e-10.
   */
  void
  expect_bar_stiffness(fe::FarField           &f,
                       const FarFieldSettings &s,
                       const char             *label)
  {
    const double u = 1e-6;
    const auto   x = static_solution(f, u);
    f.set_state(zero, zero, u);
    std::copy(x.data(), x.data() + x.size(), f.displacement.begin());
    f.update_forces();
    const double H = s.y_top - s.y_bottom;
    const double C11
      = E * lattice::effective_cubic_stiffness(s.poissons_ratio)[0];
    const double expected  = C11 * s.width * s.thickness / H;
    const double reaction  = f.face_force(fe::Face::bottom, 1);
    const double grip_pull = f.face_force(fe::Face::top, 1);
    EXPECT_NEAR(reaction / u, expected, 1e-10 * expected);
    EXPECT_NEAR(-grip_pull / u, expected, 1e-10 * expected);
    std::printf("%s: k = %.10g N/m, C11 W T / H = %.10g N/m\n",
                label,
                reaction / u,
                expected);
  }

  /// The largest eigenvalue of M^-1/2 K M^-1/2 over the free DOFs, by a
  /// dense symmetric eigensolver (the meshes are small), as a frequency
  /// [rad/s].
  double
  largest_frequency(const fe::FarField &f)
  {
    const Eigen::SparseMatrix<double> K = to_eigen(f);
    std::vector<Eigen::Index>         free;
    for (Eigen::Index i = 0; i < K.rows(); ++i)
      if (f.inverse_mass[i] > 0)
        free.push_back(i);
    Eigen::MatrixXd       D(free.size(), free.size());
    const Eigen::MatrixXd Kd(K);
    for (std::size_t i = 0; i < free.size(); ++i)
      for (std::size_t j = 0; j < free.size(); ++j)
        D(i, j)
          = Kd(free[i], free[j])
            * std::sqrt(f.inverse_mass[free[i]] * f.inverse_mass[free[j]]);
    return std::sqrt(
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D, Eigen::EigenvaluesOnly)
        .eigenvalues()
        .maxCoeff());
  }

  /// A rod fixed at y = 0, free at the top, 20 L long: settings from @p s.
  FarFieldSettings
  rod(FarFieldSettings s)
  {
    s.width           = 2 * L;
    s.y_top           = 20 * L;
    s.fine_bottom     = 0;
    s.fine_top        = 20 * L;
    s.lateral_rollers = true;
    s.bottom          = fe::FaceLoad::fixed;
    return s;
  }

  /**
   * The rod of rod() started in its first mode: the period of the tip's
   * zero crossings gives omega_1 = pi c / (2 H), c = sqrt(C11 / rho), within
   * 0.2 %, and the energy drifts by less than 1e-3 (undamped).
   */
  void
  expect_first_rod_frequency(fe::FarField           &f,
                             const FarFieldSettings &s,
                             const char             *label)
  {
    const double H = s.y_top;
    const double c = std::sqrt(
      E * lattice::effective_cubic_stiffness(s.poissons_ratio)[0] / rho);
    const double w1 = M_PI * c / (2 * H);
    const double a  = 1e-6;
    f.set_state(
      [&](const std::array<double, 3> &x) {
        return std::array<double, 3>{
          {0, a * std::sin(M_PI * x[1] / (2 * H)), 0}};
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
    std::printf("%s: omega_1 = %.6g rad/s (closed form %.6g, ratio %.6f), "
                "energy drift %.2e\n",
                label,
                w_h,
                w1,
                w_h / w1,
                max_error / e0);
  }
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
  FarFieldSettings s = box(GetParam(), 0.2);
  s.lateral_rollers  = true;
  s.bottom           = fe::FaceLoad::fixed;
  s.top              = fe::FaceLoad::driven;
  ElasticFarField f(s);
  expect_bar_stiffness(f, s, ("degree " + std::to_string(GetParam())).c_str());
}

TEST_P(FarFieldDegree, GershgorinBoundsTheLargestFrequency)
{
  FarFieldSettings s = box(GetParam(), 0.25);
  s.bottom           = fe::FaceLoad::fixed;
  const ElasticFarField f(s);
  const double          bound = f.max_frequency_bound();
  const double          omega = largest_frequency(f);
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
  const FarFieldSettings s = rod(box(GetParam(), 0.25));
  ElasticFarField        f(s);
  expect_first_rod_frequency(f,
                             s,
                             ("degree " + std::to_string(GetParam())).c_str());
}

INSTANTIATE_TEST_SUITE_P(Q,
                         FarFieldDegree,
                         ::testing::Values(1u, 2u),
                         [](const auto &info)
                         { return "Q" + std::to_string(info.param); });

// ------------------------------------------------------ 2D plane strain --

namespace
{
  using ElasticFarField2 = fe::ElasticFarField<2>;

  /// A box 16 L wide, one L thick, 40 L high with a fine band of 4 L at
  /// its top (a lower far field) and cells up to 8 L.
  FarFieldSettings
  box2(const unsigned int degree, const double nu)
  {
    FarFieldSettings s = box(degree, nu);
    s.width            = 16 * L;
    s.y_top            = 40 * L;
    s.fine_bottom      = 36 * L;
    s.fine_top         = 40 * L;
    s.max_cell_size    = 8 * L;
    return s;
  }

  std::vector<dealii::Point<2>>
  support_points2(const ElasticFarField2 &f)
  {
    std::map<dealii::types::global_dof_index, dealii::Point<2>> map;
    dealii::DoFTools::map_dofs_to_support_points(f.mapping(),
                                                 f.dof_handler(),
                                                 map);
    std::vector<dealii::Point<2>> points(f.locally_owned_dofs().n_elements());
    for (const auto &[g, p] : map)
      if (f.locally_owned_dofs().is_element(g))
        points[f.locally_owned_dofs().index_within_set(g)] = p;
    return points;
  }
} // namespace

class FarField2D : public ::testing::TestWithParam<unsigned int>
{
};

TEST_P(FarField2D, GradedMeshWithHangingNodes)
{
  const FarFieldSettings s = box2(GetParam(), 0.25);
  const ElasticFarField2 f(s);
  unsigned int           fine = 0, coarse = 0;
  for (const auto &cell : f.dof_handler().active_cell_iterators())
  {
    const double size = cell->extent_in_direction(0);
    if (cell->center()[1] > s.fine_bottom)
    {
      EXPECT_NEAR(size, L, 1e-12 * L);
      EXPECT_NEAR(cell->extent_in_direction(1), L, 1e-12 * L);
      ++fine;
    }
    coarse += size > 7.9 * L;
  }
  std::printf("2D Q%u: %u cells (%u of one module over the fine band, %u "
              "of 8 L; uniform: %u), %u DOFs, %zu constrained by hanging "
              "nodes\n",
              GetParam(),
              f.n_cells(),
              fine,
              coarse,
              16u * 40u,
              unsigned(f.n_dofs()),
              f.n_constrained_dofs());
  EXPECT_EQ(fine, 16u * 4u);
  EXPECT_GT(coarse, 0u);
  EXPECT_LT(f.n_cells(), 16u * 40u / 3);
  EXPECT_GT(f.n_constrained_dofs(), 0u);
  EXPECT_EQ(f.dimension(), 2u);
}

TEST_P(FarField2D, LumpedMassIsPositiveAndSumsToRhoV)
{
  FarFieldSettings s = box2(GetParam(), 0.25);
  for (const bool weighted : {false, true})
  {
    if (weighted)
      s.weight = [&](const double y)
      { return (y - s.y_bottom) / (s.y_top - s.y_bottom); };
    const ElasticFarField2 f(s);
    std::array<double, 2>  total{{0, 0}};
    double                 smallest = 1e300;
    for (std::size_t i = 0; i < f.inverse_mass.size(); ++i)
      if (!f.is_constrained(i))
      {
        total[f.dof_component(i)] += f.mass.begin()[i];
        smallest = std::min(smallest, f.mass.begin()[i]);
      }
      else
        EXPECT_EQ(f.mass.begin()[i], 0.0);
    const double V = s.width * s.thickness * (s.y_top - s.y_bottom);
    for (unsigned int d = 0; d < 2; ++d)
      EXPECT_NEAR(total[d], (weighted ? 0.5 : 1.0) * rho * V, 1e-12 * rho * V)
        << "component " << d << (weighted ? " weighted" : "");
    EXPECT_GT(smallest, 0.0);
    std::printf("2D Q%u %s: sum m = %.12g (rho V = %.12g), smallest m = "
                "%.3g kg\n",
                GetParam(),
                weighted ? "weighted" : "plain",
                total[1],
                (weighted ? 0.5 : 1.0) * rho * V,
                smallest);
  }
}

TEST_P(FarField2D, PatchTestAffineDisplacement)
{
  for (const double nu : {0.25, 0.2})
  {
    const FarFieldSettings s = box2(GetParam(), nu);
    ElasticFarField2       f(s);
    const double           G[2][2] = {{1.0e-4, 2.0e-4}, {-1.0e-4, 3.0e-4}};
    // set_state() keeps fixed DOFs at 0; none here but the constrained
    // ones, which follow from the others.
    f.set_state(
      [&](const std::array<double, 3> &x)
      {
        return std::array<double, 3>{{G[0][0] * x[0] + G[0][1] * x[1],
                                      G[1][0] * x[0] + G[1][1] * x[1],
                                      0}};
      },
      zero,
      0.0);
    const std::vector<dealii::Point<2>> x   = support_points2(f);
    const double                        tol = 1e-9 * L;
    const double      force_scale = E * 3e-4 * L * s.thickness; // E eps h T
    double            interior = 0, boundary = 0;
    double            moment[2][2] = {};
    const double     *force        = f.force.begin();
    unsigned int      n_parents = 0; // interior DOFs a hanging node depends on
    std::vector<bool> parent(x.size(), false);
    for (const auto &line : f.hanging_node_constraints().get_lines())
      for (const auto &[p, w] : line.entries)
        parent[f.locally_owned_dofs().index_within_set(p)] = true;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      if (f.is_constrained(i))
        continue;
      const bool on_boundary = x[i][0] < tol || x[i][0] > s.width - tol
                               || x[i][1] < tol || x[i][1] > s.y_top - tol;
      (on_boundary ? boundary : interior)
        = std::max(on_boundary ? boundary : interior, std::abs(force[i]));
      n_parents += !on_boundary && parent[i];
      for (unsigned int j = 0; j < 2; ++j)
        moment[f.dof_component(i)][j] -= force[i] * x[i][j];
    }
    EXPECT_GT(n_parents, 0u);
    EXPECT_LT(interior, 1e-9 * force_scale) << "nu " << nu;
    EXPECT_GT(boundary, 1e-2 * force_scale);

    const std::array<double, 3> c = lattice::effective_cubic_stiffness(nu);
    const double                e[2][2] = {{G[0][0], 0.5 * (G[0][1] + G[1][0])},
                                           {0.5 * (G[0][1] + G[1][0]), G[1][1]}};
    const double V = s.width * s.thickness * (s.y_top - s.y_bottom);
    const double sigma[2][2]
      = {{E * (c[0] * e[0][0] + c[1] * e[1][1]), 2 * E * c[2] * e[0][1]},
         {2 * E * c[2] * e[0][1], E * (c[1] * e[0][0] + c[0] * e[1][1])}};
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int j = 0; j < 2; ++j)
        EXPECT_NEAR(moment[i][j] / V, sigma[i][j], 1e-10 * E * 3e-4)
          << "sigma_" << i << j << " nu " << nu;
    std::printf("2D Q%u nu %.2f: largest force at interior DOFs %.3g N (%u "
                "of them parents of hanging nodes; scale E eps h T = %.3g "
                "N)\n",
                GetParam(),
                nu,
                interior,
                n_parents,
                force_scale);
  }
}

TEST_P(FarField2D, StaticStiffnessOfABarInUniaxialPlaneStrain)
{
  FarFieldSettings s = box2(GetParam(), 0.2);
  s.lateral_rollers  = true;
  s.bottom           = fe::FaceLoad::fixed;
  s.top              = fe::FaceLoad::driven;
  ElasticFarField2 f(s);
  expect_bar_stiffness(f, s, ("2D Q" + std::to_string(GetParam())).c_str());
}

TEST_P(FarField2D, FrequencyBoundsTheLargestFrequency)
{
  FarFieldSettings s = box2(GetParam(), 0.25);
  s.bottom           = fe::FaceLoad::fixed;
  const ElasticFarField2 f(s);
  const double           bound = f.max_frequency_bound();
  const double           omega = largest_frequency(f);
  EXPECT_GE(f.gershgorin_frequency_bound(), omega);
  EXPECT_GE(f.element_frequency_bound(), omega);
  EXPECT_GE(bound, omega);
  // Q1 hanging nodes have weights 1/2: the element bound is proven and
  // used, as tight as in 3D. Q2 hanging nodes have negative weights, for
  // which the element bound is not proven (it holds here, but a stable step
  // must not rest on that): the step uses Gershgorin.
  EXPECT_EQ(f.element_bound_is_proven(), GetParam() == 1);
  if (GetParam() == 1)
    EXPECT_LT(bound, 1.3 * omega);
  else
    EXPECT_EQ(bound, f.gershgorin_frequency_bound());
  std::printf("2D Q%u: Gershgorin %.4g, element bound %.4g (%s), largest "
              "eigenvalue %.4g rad/s (ratio %.3f); stable step 2/omega = "
              "%.3f L/c_p\n",
              GetParam(),
              f.gershgorin_frequency_bound(),
              f.element_frequency_bound(),
              f.element_bound_is_proven() ? "proven, used" : "not proven",
              omega,
              bound / omega,
              2.0 / bound / (L / std::sqrt(1.2 * E / rho)));
}

TEST_P(FarField2D, LowestAxialFrequencyOfAFixedFreeRod)
{
  // Uniform cells (largest cell size = cell size): the same rod as in 3D.
  FarFieldSettings s = rod(box(GetParam(), 0.25));
  s.max_cell_size    = L;
  ElasticFarField2 f(s);
  EXPECT_EQ(f.n_cells(), 40u);
  expect_first_rod_frequency(f,
                             s,
                             ("2D Q" + std::to_string(GetParam())).c_str());
}

TEST_P(FarField2D, InterpolationIsCondensedOntoUnconstrainedDofs)
{
  // N at points all over the graded mesh (also in cells with hanging
  // nodes): its rows sum to one, it refers to unconstrained DOFs only, and
  // it reproduces an affine field exactly from the unconstrained values.
  const FarFieldSettings s = box2(GetParam(), 0.25);
  ElasticFarField2       f(s);
  const double           G[2][2] = {{1.0e-4, 2.0e-4}, {-1.0e-4, 3.0e-4}};
  auto                   field   = [&](const std::array<double, 3> &x)
  {
    return std::array<double, 3>{
      {G[0][0] * x[0] + G[0][1] * x[1], G[1][0] * x[0] + G[1][1] * x[1], 0}};
  };
  f.set_state(field, zero, 0.0);
  std::mt19937_64                        rng(5);
  std::uniform_real_distribution<double> ux(0, s.width), uy(0, s.y_top);
  std::vector<std::array<double, 3>>     points(200);
  for (auto &p : points)
    p = {{ux(rng), uy(rng), 0.0}};
  std::vector<std::array<double, 2>> sum(points.size(), {{0, 0}}),
    value(points.size(), {{0, 0}});
  unsigned int constrained_entries = 0;
  for (const fe::InterpolationEntry &e : f.interpolation_at(points))
  {
    const std::size_t i = f.locally_owned_dofs().index_within_set(e.dof);
    constrained_entries += f.is_constrained(i);
    sum[e.point][e.component] += e.value;
    value[e.point][e.component] += e.value * f.displacement.begin()[i];
  }
  double worst = 0;
  for (std::size_t k = 0; k < points.size(); ++k)
    for (unsigned int d = 0; d < 2; ++d)
    {
      EXPECT_NEAR(sum[k][d], 1.0, 1e-12);
      worst = std::max(worst, std::abs(value[k][d] - field(points[k])[d]));
    }
  EXPECT_EQ(constrained_entries, 0u);
  EXPECT_LT(worst, 1e-12 * 3e-4 * s.y_top);
  std::printf("2D Q%u: interpolation at %zu points, largest error of an "
              "affine field %.2e m (scale %.2e m)\n",
              GetParam(),
              points.size(),
              worst,
              3e-4 * s.y_top);
}

INSTANTIATE_TEST_SUITE_P(Q,
                         FarField2D,
                         ::testing::Values(1u, 2u),
                         [](const auto &info)
                         { return "Q" + std::to_string(info.param); });
