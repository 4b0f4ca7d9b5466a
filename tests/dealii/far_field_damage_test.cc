// Tests of the far field's damage law (fe::CellDamage,
// constitutive::DamageCurve; doc/hybrid.md section 10). The curve of the
// tests: d = 0 up to kappa = 1e-4, 0.2 at 2e-4, 0.45 at 4e-4 (its peak),
// linear in between, so that the stress (1 - d) E' eps still rises up to
// the peak, as a lattice's bulk response does before its peak. Expected
// numbers:
// - uniaxial stress between sliding faces in plane strain (the affine field
//   of fe_sliding_faces_test: u_x = -(C12/C11) eps (x - W/2), u_y = eps y,
//   an exact static state) after one step that updates the damage: every
//   cell's largest principal strain is eps, so the reaction is
//   (1 - d(kappa)) E' eps W T with E' = E (C11 - C12^2 / C11) and kappa the
//   largest eps so far, to 1e-9: the calibrated curve at its points and in
//   between (loading), the secant on unloading (d stays at kappa's), and no
//   softening past the peak (d stays 0.45 at twice the peak strain, the
//   stress grows). 2D Q1 with hanging nodes and the middle constraint, 3D
//   Q1.
// - below the first damage the far field is the elastic one, bit for bit
//   (the patch test stays exact): the same forces after 50 steps.
// - a damped pull into the damage, ramped over four periods of the lowest
//   axial mode to eps = 4e-4 and held: the energy balance closes to 1e-6 of
//   the external work with the dissipation of the damage counted (measured
//   1e-14), and with the damage updated every step that dissipation is the
//   quasi-static one of a uniform strain, V int_0^eps E' x^2 / 2 d'(x) dx,
//   to 1e-3 (measured 1.0001); evaluated every 10 steps it is 2.2 % more
//   (each evaluation books the damage of 10 steps at the strain of the
//   last: the lag; this pull reaches the peak in 900 steps, a run in
//   thousands), and applied only once a cell's damage has grown by 0.01
//   (FarFieldSettings::damage_tolerance; the default is 0.002), 0.3 % (the
//   damage still pending at the end is not dissipated yet): within 3 %
//   both.
// - a checkpoint state taken mid-pull and restored into a new far field
//   continues bit for bit like the original.
#include <ldemfem/constitutive/damage_curve.h>
#include <ldemfem/fe/elastic_far_field.h>
#include <ldemfem/lattice/lattice.h>

#include <gtest/gtest.h>

#include "mpi_environment.h"
#include "pulled_box.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

using namespace ldemfem;
using fe::FaceSlip;
using fe::FarFieldSettings;

namespace
{
  constexpr double E = 75e9, rho = 2700, L = 0.005, nu = 0.25;

  const constitutive::DamageCurve curve({0.0, 1e-4, 2e-4, 4e-4},
                                        {0.0, 0.0, 0.2, 0.45});

  /// The box of pulled_box.h between sliding faces: 2D 24 L wide (its
  /// lower middle inside a coarse cell: the constraint u_b = -u_a) with
  /// hanging nodes, 3D 4 L wide.
  FarFieldSettings
  settings(const unsigned int dim, const bool damaged)
  {
    FarFieldSettings s = ldemfem_test::pulled_box(
      dim, dim == 2 ? 24 : 4, 1, nu, FaceSlip::sliding, FaceSlip::sliding, L);
    if (damaged)
      s.damage = curve;
    return s;
  }

  std::unique_ptr<fe::FarField>
  make(const unsigned int dim, const FarFieldSettings &s)
  {
    if (dim == 2)
      return std::make_unique<fe::ElasticFarField<2>>(s);
    return std::make_unique<fe::ElasticFarField<3>>(s);
  }

  /// E' = E (C11 - C12^2 / C11): the modulus in uniaxial plane-strain
  /// stress.
  double
  uniaxial_modulus()
  {
    const auto c = lattice::effective_cubic_stiffness(nu);
    return E * (c[0] - c[1] * c[1] / c[0]);
  }

  /// The uniaxial state at strain @p eps, at rest.
  void
  set_uniaxial(fe::FarField &f, const double eps)
  {
    const auto   c     = lattice::effective_cubic_stiffness(nu);
    const double ratio = c[1] / c[0];
    const double W     = f.settings().width;
    f.set_state(
      [=](const std::array<double, 3> &x)
      {
        return std::array<double, 3>{
          {-ratio * eps * (x[0] - 0.5 * W), eps * x[1], 0.0}};
      },
      [](const std::array<double, 3> &) {
        return std::array<double, 3>{{0, 0, 0}};
      },
      eps * f.settings().y_top);
  }
} // namespace

TEST(FarFieldDamage, CurveInterpolatesAndHoldsPastThePeak)
{
  EXPECT_EQ(curve.damage(0.0), 0.0);
  EXPECT_EQ(curve.damage(5e-5), 0.0);
  EXPECT_NEAR(curve.damage(1.5e-4), 0.1, 1e-15);
  EXPECT_NEAR(curve.damage(3e-4), 0.325, 1e-15);
  EXPECT_EQ(curve.damage(4e-4), 0.45);
  EXPECT_EQ(curve.damage(1.0), 0.45);
}

TEST(FarFieldDamage, UniaxialStressFollowsTheCurveUnloadsAlongTheSecant)
{
  // (strain, the largest strain so far) in the order applied.
  const std::vector<std::pair<double, double>> path{{5e-5, 5e-5},
                                                    {1e-4, 1e-4},
                                                    {1.5e-4, 1.5e-4},
                                                    {2e-4, 2e-4},
                                                    {3e-4, 3e-4},
                                                    {2e-4, 3e-4},
                                                    {4e-4, 4e-4},
                                                    {1e-4, 4e-4},
                                                    {8e-4, 8e-4}};
  const double                                 Ep = uniaxial_modulus();
  for (const unsigned int dim : {2u, 3u})
  {
    FarFieldSettings s = settings(dim, true);
    s.damage_interval  = 1;
    auto f             = make(dim, s);
    f->set_time_step(1e-12, 0.0);
    const double area = s.width * s.thickness;
    for (const auto &[eps, kappa] : path)
    {
      set_uniaxial(*f, eps);
      f->step(eps * s.y_top);
      const double stress   = f->face_force(fe::Face::bottom, 1) / area;
      const double expected = (1.0 - curve.damage(kappa)) * Ep * eps;
      std::printf("%uD: eps %.1e (largest %.1e): sigma %.6e Pa, (1 - d) E' "
                  "eps %.6e Pa\n",
                  dim,
                  eps,
                  kappa,
                  stress,
                  expected);
      EXPECT_NEAR(stress / expected, 1.0, 1e-9);
    }
  }
}

TEST(FarFieldDamage, BelowTheFirstDamageItIsTheElasticFarField)
{
  for (const unsigned int dim : {2u, 3u})
  {
    auto elastic = make(dim, settings(dim, false));
    auto damaged = make(dim, settings(dim, true));
    for (fe::FarField *f : {elastic.get(), damaged.get()})
    {
      set_uniaxial(*f, 5e-5);
      f->set_time_step(0.5 * 2.0 / f->max_frequency_bound(), 0.0);
      for (int n = 1; n <= 50; ++n)
        f->step(5e-5 * f->settings().y_top * (1.0 + 1e-4 * n));
    }
    for (std::size_t i = 0; i < elastic->locally_owned_dofs().n_elements(); ++i)
    {
      ASSERT_EQ(elastic->force.begin()[i], damaged->force.begin()[i]);
      ASSERT_EQ(elastic->displacement.begin()[i],
                damaged->displacement.begin()[i]);
    }
    EXPECT_EQ(damaged->energies().fracture, 0.0);
  }
}

TEST(FarFieldDamage, DampedPullClosesTheEnergyBalance)
{
  const unsigned int dim = 2;
  for (const auto &[interval, tolerance] :
       std::vector<std::pair<unsigned int, double>>{{1, 0.0},
                                                    {10, 0.0},
                                                    {10, 0.01}})
  {
    FarFieldSettings s = settings(dim, true);
    s.damage_interval  = interval;
    s.damage_tolerance = tolerance;
    auto         f     = make(dim, s);
    const double H     = s.y_top;
    const double w1    = M_PI * std::sqrt(E / rho) / (2 * H);
    const double T1    = 2 * M_PI / w1;
    const double dt    = 0.9 * 2.0 / f->max_frequency_bound();
    const double eps   = 4e-4;
    f->set_time_step(dt, 2.0 * w1);
    const std::size_t steps = std::lround(12 * T1 / dt);
    for (std::size_t n = 1; n <= steps; ++n)
    {
      const double t = n * dt;
      f->step(
        eps * H
        * (t < 4 * T1 ? 0.5 * (1.0 - std::cos(M_PI * t / (4 * T1))) : 1.0));
    }
    const auto e = f->energies();
    // Quasi-static and uniform: V E'/2 int x^2 d'(x) dx over the two sloped
    // pieces (slope 2000 on [1e-4, 2e-4], 1250 on [2e-4, 4e-4]).
    const double V = s.width * H * s.thickness;
    const double expected
      = V * 0.5 * uniaxial_modulus()
        * (2000.0 * (8e-12 - 1e-12) + 1250.0 * (64e-12 - 8e-12)) / 3.0;
    std::printf("damped pull to eps %.0e (%zu steps, damage every %u, "
                "applied by %.2f): W %.6e J, elastic %.6e, kinetic %.2e, "
                "damping %.3e, damage %.6e J (uniform quasi-static %.6e, "
                "ratio %.4f); balance error %.2e of W\n",
                eps,
                steps,
                interval,
                tolerance,
                e.external_work,
                e.elastic,
                e.kinetic,
                e.damping,
                e.fracture,
                expected,
                e.fracture / expected,
                e.balance_error() / e.external_work);
    EXPECT_LT(std::abs(e.balance_error()), 1e-6 * e.external_work);
    if (interval == 1 && tolerance == 0.0)
    {
      EXPECT_NEAR(e.fracture / expected, 1.0, 1e-3);
    }
    else // the lag (see the file's comment)
    {
      EXPECT_NEAR(e.fracture / expected, 1.0, 0.03);
    }
  }
}

TEST(FarFieldDamage, CheckpointStateContinuesBitForBit)
{
  for (const unsigned int dim : {2u, 3u})
  {
    const FarFieldSettings s  = settings(dim, true);
    auto                   a  = make(dim, s);
    const double           dt = 0.9 * 2.0 / a->max_frequency_bound();
    const double           H  = s.y_top;
    a->set_time_step(dt, 1e3);
    const auto grip = [&](const std::size_t n) { return 3e-4 * H * n / 400.0; };
    for (std::size_t n = 1; n <= 203; ++n) // not a multiple of the interval
      a->step(grip(n));
    const std::vector<double> state = a->checkpoint_state();
    auto                      b     = make(dim, s);
    b->set_time_step(dt, 1e3);
    b->restore_checkpoint_state(state);
    for (std::size_t n = 204; n <= 400; ++n)
    {
      a->step(grip(n));
      b->step(grip(n));
    }
    EXPECT_GT(a->energies().fracture, 0.0);
    EXPECT_EQ(a->energies().fracture, b->energies().fracture);
    EXPECT_EQ(a->energies().elastic, b->energies().elastic);
    for (std::size_t i = 0; i < a->locally_owned_dofs().n_elements(); ++i)
      ASSERT_EQ(a->displacement.begin()[i], b->displacement.begin()[i]);
  }
}

TEST(FarFieldDamage, CurveChecksItsPoints)
{
  using C = constitutive::DamageCurve;
  EXPECT_THROW(C({0.0, 1e-4}, {0.0}), std::invalid_argument);
  EXPECT_THROW(C({0.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(C({0.0, 1e-4}, {0.1, 0.2}), std::invalid_argument);
  EXPECT_THROW(C({0.0, 0.0}, {0.0, 0.2}), std::invalid_argument);
  EXPECT_THROW(C({0.0, 1e-4, 2e-4}, {0.0, 0.3, 0.2}), std::invalid_argument);
  EXPECT_THROW(C({0.0, 1e-4}, {0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(C({-1e-4, 1e-4}, {0.0, 0.2}), std::invalid_argument);
  // The secant of sigma = E0 eps (1 - a eps) is d = a eps; a sample with a
  // strain below the largest so far adds no point, and the damage never
  // falls.
  const double E0 = 80e9, a = 1000.0;
  const C      c = C::from_secant({1e-4, 2e-4, 1.5e-4, 3e-4, 4e-4},
                             {E0 * 1e-4 * (1 - a * 1e-4),
                                   E0 * 2e-4 * (1 - a * 2e-4),
                                   0.0,
                                   E0 * 3e-4 * (1 - a * 3e-4),
                                   E0 * 4e-4 * (1 - 0.5 * a * 4e-4)},
                             E0);
  ASSERT_EQ(c.strains().size(), 5u);
  EXPECT_EQ(c.strains()[0], 0.0);
  EXPECT_NEAR(c.damages()[1], 0.1, 1e-12);
  EXPECT_NEAR(c.damages()[2], 0.2, 1e-12);
  EXPECT_NEAR(c.damages()[3], 0.3, 1e-12);
  EXPECT_NEAR(c.damages()[4], 0.3, 1e-12); // 0.2 measured: no healing
}
