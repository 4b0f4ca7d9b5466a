// Tests of what the far field's gripped faces do along x (fe::FaceSlip,
// Grips/Lateral restraint on the hybrid's FE faces, doc/hybrid.md section
// 2): clamped (x held), sliding (frictionless platens: x free, the middle
// held as the lattice holds it, loading::apply_fixed_grips()) and
// sliding_unpinned (x free everywhere). Expected numbers:
// - uniaxial stress: a box between sliding faces (lower face fixed in y,
//   upper one driven to u = eps H) in plane strain (eps_zz = 0) has
//   sigma_xx = C11 eps_xx + C12 eps_yy = 0, so eps_xx = -(C12 / C11) eps_yy
//   and the static solution is the affine field
//     u_x = -(C12 / C11) eps (x - W/2),   u_y = eps (y - y_b),
//   with the lattice's cubic C11, C12 (lattice::effective_cubic_stiffness;
//   C12 / C11 = nu / (1 - nu) at nu = 1/4). It lies in the FE space (Q1 and
//   Q2, with hanging nodes: the patch test of fe_far_field_test) and meets
//   every support: u_x(W/2) = 0 where the middle is a node, and
//   u_b = -u_a where the middle W/2 is the midpoint of a face edge (the
//   field is odd about W/2). So the static solve reproduces it at every DOF
//   to round-off (1e-10 of eps W, the constrained ones filled in by
//   AffineConstraints::distribute()), each edge x = 0, W moves in by
//   (C12 / C11) eps W / 2, no node carries an x-force (sigma_xx = sigma_xy
//   = 0; 1e-10 of the reaction, the held middle's reaction included), and
//   the reaction is sigma_yy W T with sigma_yy = (C11 - C12^2 / C11) eps:
//   k = (C11 - C12^2 / C11) W T / H to 1e-10. Clamped faces restrain the
//   contraction: their reaction is larger (printed; a few per cent here).
// - DOF kinds on each face, per choice: clamped holds every x; sliding
//   holds x only at the lattice's middle nodes (x = W/2 if W/L is even,
//   W/2 -+ L/2 if odd; in 3D every node along z there), or, if that is not
//   a node (2D Q1, coarse face cells, an odd number of them), no x-DOF and
//   one constrained DOF; sliding_unpinned holds no x; y is fixed (lower
//   face) or driven (upper face) and z fixed (3D) on every face in every
//   case. Hand-counted for each mesh below.
// - the middle constraint keeps the mass exact (the condensed x-masses
//   still sum to rho V, all positive: the mass of b goes to a with the
//   weight |-1|), the element frequency bound stays proven for Q1 and both
//   bounds stay above the largest eigenvalue (dense solver); an explicit,
//   critically damped run to rest between sliding faces reaches the static
//   reaction to 1e-4 and closes its energy balance to 1e-6 of the work.
#include <ldemfem/fe/elastic_far_field.h>
#include <ldemfem/lattice/lattice.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "far_field_static.h"
#include "mpi_environment.h"
#include "pulled_box.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

using namespace ldemfem;
using fe::FaceSlip;
using fe::FarFieldSettings;
using time_integration::DofKind;

namespace
{
  constexpr double E = 75e9, rho = 2700, L = 0.005;

  /// One of the meshes of the tests: dimension, degree, width in modules,
  /// and the hand count of its face nodes and middle nodes (see below).
  struct Mesh
  {
    unsigned int dim, degree, n_x;
    /// Support points per component on the lower and upper face.
    unsigned int lower_nodes, upper_nodes;
    /// Of those, at the lattice's middle (x = W/2, or W/2 -+ L/2).
    unsigned int lower_middle, upper_middle;
    /// Whether the lower face's middle is the midpoint of a face edge.
    bool        lower_pair;
    const char *label;
  };

  // 2D: 40 L high, the fine band (cells of L) over its top 4 L, coarse
  // cells of 8 L at the bottom (the hybrid's lower far field upside down:
  // the driven face is the fine one). 24 L: 3 coarse cells at the bottom,
  // W/2 = 12 L the midpoint of the middle one (a = 8 L, b = 16 L); 16 L: 2,
  // W/2 a vertex; 15 L: uniform cells of L (no power of two divides 15),
  // the two nodes at W/2 -+ L/2 held as the lattice holds them. Q2 has
  // nodes every 4 L at the bottom, W/2 among them. 3D: 14 L high, cells of
  // L in x and z, one module thick (two z-layers of Q1 nodes, three of Q2).
  const Mesh meshes[]
    = {{2, 1, 24, 4, 25, 0, 1, true, "2D Q1, W = 24 L (middle inside a cell)"},
       {2, 1, 16, 3, 17, 1, 1, false, "2D Q1, W = 16 L (middle a vertex)"},
       {2, 1, 15, 16, 16, 2, 2, false, "2D Q1, W = 15 L (odd)"},
       {2, 2, 24, 7, 49, 1, 1, false, "2D Q2, W = 24 L"},
       {3, 1, 4, 10, 10, 2, 2, false, "3D Q1, W = 4 L"},
       {3, 1, 5, 12, 12, 4, 4, false, "3D Q1, W = 5 L (odd)"},
       {3, 2, 4, 27, 27, 3, 3, false, "3D Q2, W = 4 L"}};

  FarFieldSettings
  settings(const Mesh    &m,
           const double   nu,
           const FaceSlip lower,
           const FaceSlip upper)
  {
    return ldemfem_test::pulled_box(
      m.dim, m.n_x, m.degree, nu, lower, upper, L);
  }

  std::unique_ptr<fe::FarField>
  make(const Mesh &m, const FarFieldSettings &s)
  {
    if (m.dim == 2)
      return std::make_unique<fe::ElasticFarField<2>>(s);
    return std::make_unique<fe::ElasticFarField<3>>(s);
  }

  /// The support point of each locally owned DOF (z = 0 in 2D).
  template <int dim>
  std::vector<std::array<double, 3>>
  points_of(const fe::ElasticFarField<dim> &f)
  {
    std::map<dealii::types::global_dof_index, dealii::Point<dim>> map;
    dealii::DoFTools::map_dofs_to_support_points(f.mapping(),
                                                 f.dof_handler(),
                                                 map);
    std::vector<std::array<double, 3>> points(
      f.locally_owned_dofs().n_elements());
    for (const auto &[g, p] : map)
      if (f.locally_owned_dofs().is_element(g))
        points[f.locally_owned_dofs().index_within_set(g)]
          = {{p[0], p[1], dim == 3 ? p[dim - 1] : 0.0}};
    return points;
  }

  std::vector<std::array<double, 3>>
  points_of(const fe::FarField &f)
  {
    if (f.dimension() == 2)
      return points_of(dynamic_cast<const fe::ElasticFarField<2> &>(f));
    return points_of(dynamic_cast<const fe::ElasticFarField<3> &>(f));
  }

  /// @p u with its constrained entries filled in from the others.
  dealii::TrilinosWrappers::MPI::Vector
  distributed(const fe::FarField                          &f,
              const dealii::TrilinosWrappers::MPI::Vector &u)
  {
    dealii::TrilinosWrappers::MPI::Vector v(u);
    if (f.dimension() == 2)
      dynamic_cast<const fe::ElasticFarField<2> &>(f)
        .hanging_node_constraints()
        .distribute(v);
    else
      dynamic_cast<const fe::ElasticFarField<3> &>(f)
        .hanging_node_constraints()
        .distribute(v);
    return v;
  }

  const fe::VectorField zero = [](const std::array<double, 3> &) {
    return std::array<double, 3>{{0, 0, 0}};
  };

  /// The far field in its static state at the grip displacement @p u [m].
  void
  set_static(fe::FarField &f, const double u)
  {
    const Eigen::VectorXd x = ldemfem_test::far_field_static_solution(f, u);
    f.set_state(zero, zero, u);
    std::copy(x.data(), x.data() + x.size(), f.displacement.begin());
    f.update_forces();
  }

  const char *
  name(const FaceSlip slip)
  {
    return slip == FaceSlip::clamped
             ? "clamped"
             : (slip == FaceSlip::sliding ? "sliding" : "sliding_unpinned");
  }
} // namespace

TEST(SlidingFaces, UniaxialStressBetweenFrictionlessPlatens)
{
  for (const Mesh &m : meshes)
  {
    if (m.n_x % 2 == 1)
      continue; // two nodes held L apart: not exactly uniaxial (as the
                // lattice, whose two middle nodes are held too)
    for (const double nu : {0.25, 0.2})
    {
      const FarFieldSettings s
        = settings(m, nu, FaceSlip::sliding, FaceSlip::sliding);
      const auto   f     = make(m, s);
      const double H     = s.y_top - s.y_bottom;
      const double eps   = 1e-4;
      const auto   c     = lattice::effective_cubic_stiffness(nu);
      const double ratio = c[1] / c[0];
      const double k     = E * (c[0] - c[1] * ratio) * s.width * L / H;
      set_static(*f, eps * H);
      const auto points  = points_of(*f);
      const auto u       = distributed(*f, f->displacement);
      double     worst_u = 0, worst_fx = 0, edge[2] = {0, 0};
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        const auto        &x        = points[i];
        const unsigned int d        = f->dof_component(i);
        const double       expected = d == 0
                                        ? -ratio * eps * (x[0] - 0.5 * s.width)
                                        : (d == 1 ? eps * (x[1] - s.y_bottom) : 0.0);
        worst_u = std::max(worst_u, std::abs(u[i] - expected));
        if (d == 0)
        {
          worst_fx = std::max(worst_fx, std::abs(f->force.begin()[i]));
          if (x[0] < 1e-9 * L)
            edge[0] = std::max(edge[0], u[i]);
          if (x[0] > s.width - 1e-9 * L)
            edge[1] = std::min(edge[1], u[i]);
        }
      }
      const double reaction = f->face_force(fe::Face::bottom, 1);

      const auto clamped
        = make(m, settings(m, nu, FaceSlip::clamped, FaceSlip::clamped));
      set_static(*clamped, eps * H);
      const double reaction_clamped = clamped->face_force(fe::Face::bottom, 1);
      std::printf("%s, nu %.2f: u_x at the edges %+.6e, %+.6e m (closed "
                  "form -+%.6e m), largest DOF error %.1e m, largest "
                  "x-force %.1e N; k = %.10g N/m (closed form %.10g); "
                  "clamped faces %.10g N/m (+%.2f %%); %zu constrained "
                  "DOFs (clamped %zu)\n",
                  m.label,
                  nu,
                  edge[0],
                  edge[1],
                  ratio * eps * 0.5 * s.width,
                  worst_u,
                  worst_fx,
                  reaction / (eps * H),
                  k,
                  reaction_clamped / (eps * H),
                  100 * (reaction_clamped / reaction - 1),
                  f->n_constrained_dofs(),
                  clamped->n_constrained_dofs());
      EXPECT_LT(worst_u, 1e-10 * eps * s.width) << m.label;
      EXPECT_NEAR(edge[0], ratio * eps * 0.5 * s.width, 1e-10 * eps * s.width)
        << m.label;
      EXPECT_NEAR(edge[1], -ratio * eps * 0.5 * s.width, 1e-10 * eps * s.width)
        << m.label;
      EXPECT_LT(worst_fx, 1e-10 * reaction) << m.label;
      EXPECT_NEAR(reaction / (eps * H), k, 1e-10 * k) << m.label;
      EXPECT_NEAR(-f->face_force(fe::Face::top, 1) / (eps * H), k, 1e-10 * k)
        << m.label;
      EXPECT_GT(reaction_clamped, (1 + 1e-3) * reaction) << m.label;
      // The middle inside a face edge is one constrained DOF more.
      EXPECT_EQ(f->n_constrained_dofs(),
                clamped->n_constrained_dofs() + (m.lower_pair ? 1 : 0))
        << m.label;
    }
  }
}

TEST(SlidingFaces, DofKindsOnEachFace)
{
  for (const Mesh &m : meshes)
    for (const FaceSlip slip :
         {FaceSlip::clamped, FaceSlip::sliding, FaceSlip::sliding_unpinned})
    {
      const FarFieldSettings s      = settings(m, 0.25, slip, slip);
      const auto             f      = make(m, s);
      const auto             points = points_of(*f);
      // count[face][component][fixed, driven, free, constrained]
      unsigned int count[2][3][4] = {};
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        const double y = points[i][1];
        const int    face
          = y < s.y_bottom + 1e-9 * L ? 0 : (y > s.y_top - 1e-9 * L ? 1 : -1);
        if (face < 0)
          continue;
        const unsigned int kind
          = f->is_constrained(i)
              ? 3
              : (f->dof_kind(i) == DofKind::fixed
                   ? 0
                   : (f->dof_kind(i) == DofKind::driven ? 1 : 2));
        ++count[face][f->dof_component(i)][kind];
      }
      for (unsigned int face = 0; face < 2; ++face)
      {
        const unsigned int nodes  = face == 0 ? m.lower_nodes : m.upper_nodes;
        const unsigned int middle = face == 0 ? m.lower_middle : m.upper_middle;
        const bool         pair   = face == 0 && m.lower_pair;
        const std::string  where
          = std::string(m.label) + ", " + name(slip)
            + (face == 0 ? ", lower face" : ", upper face");
        // x
        const unsigned int x_fixed
          = slip == FaceSlip::clamped
              ? nodes
              : (slip == FaceSlip::sliding ? middle : 0);
        const unsigned int x_constrained
          = slip == FaceSlip::sliding && pair ? 1 : 0;
        EXPECT_EQ(count[face][0][0], x_fixed) << where;
        EXPECT_EQ(count[face][0][1], 0u) << where;
        EXPECT_EQ(count[face][0][3], x_constrained) << where;
        EXPECT_EQ(count[face][0][2], nodes - x_fixed - x_constrained) << where;
        // y: fixed on the lower face, driven on the upper one, every node.
        EXPECT_EQ(count[face][1][face == 0 ? 0 : 1], nodes) << where;
        // z (3D): fixed on both faces in every case (plane strain here;
        // loading::apply_fixed_grips() holds it on the gripped nodes too).
        if (m.dim == 3)
        {
          EXPECT_EQ(count[face][2][0], nodes) << where;
        }
        std::printf("%s: x %u fixed, %u free, %u constrained; y %u %s\n",
                    where.c_str(),
                    count[face][0][0],
                    count[face][0][2],
                    count[face][0][3],
                    count[face][1][face == 0 ? 0 : 1],
                    face == 0 ? "fixed" : "driven");
      }
    }
}

TEST(SlidingFaces, HeldMiddleKeepsMassAndFrequencyBound)
{
  // The mesh whose lower middle is the constraint u_b = -u_a.
  const Mesh            &m = meshes[0];
  const FarFieldSettings s
    = settings(m, 0.25, FaceSlip::sliding, FaceSlip::sliding);
  const fe::ElasticFarField<2> f(s);
  std::array<double, 2>        total{{0, 0}};
  double                       smallest = 1e300;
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
    EXPECT_NEAR(total[d], rho * V, 1e-12 * rho * V) << "component " << d;
  EXPECT_GT(smallest, 0.0);

  // The largest frequency of the free DOFs (dense).
  const Eigen::MatrixXd     K(ldemfem_test::far_field_stiffness(f));
  std::vector<Eigen::Index> free;
  for (Eigen::Index i = 0; i < K.rows(); ++i)
    if (f.inverse_mass[i] > 0)
      free.push_back(i);
  Eigen::MatrixXd D(free.size(), free.size());
  for (std::size_t i = 0; i < free.size(); ++i)
    for (std::size_t j = 0; j < free.size(); ++j)
      D(i, j) = K(free[i], free[j])
                * std::sqrt(f.inverse_mass[free[i]] * f.inverse_mass[free[j]]);
  const double omega = std::sqrt(
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff());
  std::printf("%s, sliding: sum m_x = %.12g kg (rho V = %.12g), smallest "
              "%.3g kg; Gershgorin %.4g, element bound %.4g (%s), largest "
              "eigenvalue %.4g rad/s\n",
              m.label,
              total[0],
              rho * V,
              smallest,
              f.gershgorin_frequency_bound(),
              f.element_frequency_bound(),
              f.element_bound_is_proven() ? "proven" : "not proven",
              omega);
  EXPECT_TRUE(f.element_bound_is_proven());
  EXPECT_GE(f.gershgorin_frequency_bound(), omega);
  EXPECT_GE(f.element_frequency_bound(), omega);
  EXPECT_LT(f.max_frequency_bound(), 1.3 * omega);
}

TEST(SlidingFaces, ExplicitRunSettlesOnTheStaticState)
{
  // Ramp the grip smoothly to u1 over four periods of the lowest axial
  // mode, hold, and let a critical damping of that mode bring the far
  // field to rest: the reaction of the static solve, the middle held.
  for (const unsigned int k : {0u, 4u})
  {
    const Mesh            &m = meshes[k];
    const FarFieldSettings s
      = settings(m, 0.25, FaceSlip::sliding, FaceSlip::sliding);
    auto         f  = make(m, s);
    const double H  = s.y_top - s.y_bottom;
    const double u1 = 1e-6;
    set_static(*f, u1);
    const double k_static = f->face_force(fe::Face::bottom, 1) / u1;
    f->set_state(zero, zero, 0.0);
    const double w1 = M_PI * std::sqrt(E / rho) / (2 * H);
    const double T1 = 2 * M_PI / w1;
    const double dt = 0.9 * 2.0 / f->max_frequency_bound();
    f->set_time_step(dt, 2.0 * w1);
    const std::size_t steps = std::lround(12 * T1 / dt);
    for (std::size_t n = 1; n <= steps; ++n)
    {
      const double t = n * dt;
      f->step(t < 4 * T1 ? 0.5 * u1 * (1.0 - std::cos(M_PI * t / (4 * T1)))
                         : u1);
    }
    const double k_lower = f->face_force(fe::Face::bottom, 1) / u1;
    const double k_upper = -f->face_force(fe::Face::top, 1) / u1;
    const auto   e       = f->energies();
    std::printf("%s, sliding: explicit run to rest (%zu steps): k lower / "
                "static - 1 = %.1e, upper %.1e; kinetic / elastic %.1e; "
                "balance error %.1e of W\n",
                m.label,
                steps,
                k_lower / k_static - 1,
                k_upper / k_static - 1,
                e.kinetic / e.elastic,
                e.balance_error() / e.external_work);
    EXPECT_NEAR(k_lower / k_static, 1.0, 1e-4);
    EXPECT_NEAR(k_upper / k_static, 1.0, 1e-4);
    EXPECT_LT(std::abs(e.balance_error()), 1e-6 * e.external_work);
  }
}

// Hinged faces (fe::FarFieldSettings::bottom_hinged, top_hinged;
// Grips/Type = rotating on the hybrid): each gripped face a rigid platen
// hinged at (W/2, y of the face). Expected: every y-DOF of a hinged face is
// driven, with u = a U + (x - W/2) theta (a = 0 on the fixed lower face, 1
// on the driven upper one); a symmetric box pulled between hinged faces
// keeps them level (theta of round-off) and settles on the fixed faces'
// static reaction; a platen set spinning (no load, no damping) exchanges its
// kinetic energy J theta'^2 / 2 with the field's elastic and kinetic energy:
// velocity Verlet keeps the total within a bound of O(dt^2) (the impulsive
// start excites the highest modes: 3e-3 and 4e-2 of it at 0.9 of the step
// bound in 2D and 3D), so the largest |E - E0| over the same time falls by
// 4 (to 10 %) when the step halves from 0.2 to 0.1 of the bound, below 1e-3
// there.
TEST(HingedFaces, DrivenMotionsOfThePlatens)
{
  for (const unsigned int k : {0u, 4u})
    for (const FaceSlip slip : {FaceSlip::clamped, FaceSlip::sliding})
    {
      const Mesh      &m = meshes[k];
      FarFieldSettings s = settings(m, 0.25, slip, slip);
      s.bottom_hinged    = true;
      s.top_hinged       = true;
      const auto f       = make(m, s);
      const auto points  = points_of(*f);
      ASSERT_EQ(f->n_platens(), 2u);
      std::array<unsigned int, 2> count{{0, 0}};
      for (const auto &d : f->driven_motions())
      {
        const auto &x = points[d.dof];
        ASSERT_EQ(f->dof_component(d.dof), 1u);
        ASSERT_NE(d.platen, fe::FarField::no_platen);
        const unsigned int face = x[1] < 1e-9 * L ? 0 : 1;
        EXPECT_EQ(d.platen, face);
        EXPECT_EQ(d.factor, face == 0 ? 0.0 : 1.0);
        EXPECT_NEAR(d.lever, x[0] - 0.5 * s.width, 1e-12 * L);
        ++count[face];
      }
      EXPECT_EQ(count[0], m.lower_nodes) << m.label;
      EXPECT_EQ(count[1], m.upper_nodes) << m.label;
      // x as the slip says: clamped every face node, sliding the middle.
      unsigned int x_fixed = 0;
      for (std::size_t i = 0; i < points.size(); ++i)
        if (f->dof_component(i) == 0 && f->dof_kind(i) == DofKind::fixed
            && !f->is_constrained(i)
            && (points[i][1] < 1e-9 * L || points[i][1] > s.y_top - 1e-9 * L))
          ++x_fixed;
      EXPECT_EQ(x_fixed,
                slip == FaceSlip::clamped ? m.lower_nodes + m.upper_nodes
                                          : m.lower_middle + m.upper_middle)
        << m.label;
      std::printf("%s, %s, hinged: %u + %u driven y-DOFs on the platens, "
                  "%u x-DOFs fixed on the faces; platen frequency bound "
                  "%.4g rad/s, bound used %.4g rad/s\n",
                  m.label,
                  name(slip),
                  count[0],
                  count[1],
                  x_fixed,
                  f->platen_frequency_bound(),
                  f->max_frequency_bound());
    }
}

TEST(HingedFaces, SymmetricPullKeepsThePlatensLevel)
{
  for (const unsigned int k : {0u, 4u})
  {
    const Mesh      &m = meshes[k];
    FarFieldSettings s
      = settings(m, 0.25, FaceSlip::clamped, FaceSlip::clamped);
    auto fixed = make(m, s);
    set_static(*fixed, 1e-6);
    const double k_fixed = fixed->face_force(fe::Face::bottom, 1) / 1e-6;
    s.bottom_hinged      = true;
    s.top_hinged         = true;
    auto         f       = make(m, s);
    const double H       = s.y_top - s.y_bottom;
    const double w1      = M_PI * std::sqrt(E / rho) / (2 * H);
    const double T1      = 2 * M_PI / w1;
    const double dt      = 0.9 * 2.0 / f->max_frequency_bound();
    const double u1      = 1e-6;
    f->set_time_step(dt, 2.0 * w1);
    const std::size_t steps   = std::lround(12 * T1 / dt);
    double            largest = 0;
    for (std::size_t n = 1; n <= steps; ++n)
    {
      const double t = n * dt;
      f->step(t < 4 * T1 ? 0.5 * u1 * (1.0 - std::cos(M_PI * t / (4 * T1)))
                         : u1);
      for (unsigned int p = 0; p < 2; ++p)
        largest = std::max(largest, std::abs(f->platen_rotation(p)));
    }
    const double reaction = f->face_force(fe::Face::bottom, 1) / u1;
    std::printf("%s, hinged, symmetric pull: largest rotation %.1e rad (u / "
                "W = %.1e), reaction / fixed faces' - 1 = %.1e\n",
                m.label,
                largest,
                u1 / s.width,
                reaction / k_fixed - 1);
    EXPECT_LT(largest, 1e-10 * u1 / s.width);
    EXPECT_NEAR(reaction / k_fixed, 1.0, 1e-4);
  }
}

TEST(HingedFaces, SpinningPlatenConservesEnergy)
{
  for (const unsigned int k : {0u, 4u})
  {
    const Mesh      &m = meshes[k];
    FarFieldSettings s
      = settings(m, 0.25, FaceSlip::sliding, FaceSlip::sliding);
    s.bottom_hinged = true;
    s.top_hinged    = true;
    std::array<double, 3> drift{};
    const double          factors[3] = {0.9, 0.2, 0.1};
    for (unsigned int j = 0; j < 3; ++j)
    {
      auto         f  = make(m, s);
      const double dt = factors[j] * 2.0 / f->max_frequency_bound();
      f->set_time_step(dt, 0.0);
      // The lower platen spinning at 1e-3 rad/s, the field at rest.
      std::vector<double> state = f->checkpoint_state();
      const std::size_t   n_all = f->n_dofs();
      ASSERT_EQ(state.size(), 3 * n_all + 4 + 6);
      state[3 * n_all + 5] = 1e-3;
      f->restore_checkpoint_state(state);
      const double e0    = f->energies().kinetic;
      double       worst = 0, largest = 0;
      const int    steps = std::lround(2000 * 0.9 / factors[j]);
      for (int n = 0; n < steps; ++n)
      {
        f->step(0.0);
        const auto e = f->energies();
        worst        = std::max(worst, std::abs(e.elastic + e.kinetic - e0));
        largest      = std::max(largest, std::abs(f->platen_rotation(0)));
        ASSERT_EQ(e.external_work, 0.0);
      }
      drift[j] = worst / e0;
      std::printf("%s, hinged, lower platen spinning, step %.1f of the "
                  "bound: J theta'^2 / 2 = %.3e J, largest |E - E0| over %d "
                  "steps %.2e of it, largest rotation %.2e rad\n",
                  m.label,
                  factors[j],
                  e0,
                  steps,
                  drift[j],
                  largest);
      EXPECT_GT(largest, 0.0);
    }
    // Bounded at 0.9 of the step bound, and second order in the step: no
    // energy leaks from the platen's bookkeeping.
    EXPECT_LT(drift[0], 0.1) << m.label;
    EXPECT_NEAR(drift[1] / drift[2], 4.0, 0.4) << m.label;
    EXPECT_LT(drift[2], 1e-3) << m.label;
  }
}
