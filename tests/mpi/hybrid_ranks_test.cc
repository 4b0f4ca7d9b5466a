// The hybrid model (lattice band + FE far fields, doc/hybrid.md) shared among
// MPI ranks (ctest runs this on 1, 2 and 3): the far fields on a
// parallel::distributed::Triangulation over MPI_COMM_WORLD, the lattice band
// shared by LatticeDynamics::set_communicator() as the simulator does it.
// The reference is the same model on one rank (MPI_COMM_SELF), computed on
// rank 0 and broadcast. Expected numbers and where they come from:
// - counts: FE cells, FE DOFs and bridged nodes are those of one rank
//   (exactly: the mesh and the bridging do not depend on the partition).
// - a loaded run of 400 steps, pulled by its upper face at 0.15 m/s with
//   mass-proportional damping, until 312 bars are past their peak (none
//   broken): bar counts exactly those of one rank; the support reaction,
//   the grip force and every energy at every 10th step, and the lattice's
//   final displacements, within 1e-10 of the largest value of each (the
//   coupling term, itself of the size of round-off, of the external work);
//   the lattice's velocities within 100 eps max|x| / dt.
//   Why not bit for bit: deal.II and Trilinos add a far-field DOF's
//   contributions from cells of two ranks in partition order (assembly and
//   compress), and the matrix-vector product adds a row in the DOF
//   numbering of the partition, so the far-field forces differ by a unit of
//   round-off. The lattice stores absolute positions (|x| up to 0.08 m
//   here, displacements of 1e-5 m), so such a difference moves a bridged
//   node by a few units of round-off of its position, eps |x| ~ 1e-17 m:
//   1e-12 of the displacement, a velocity difference of a few
//   eps |x| / dt. The coupled step is stable and elastic where it couples,
//   so these add up at most in proportion to the steps (400 times 1e-12 of
//   the displacement, 400 times eps |x| / dt); past their peak the bars
//   soften and amplify a difference. Measured: 4e-12 to 1.2e-11 of the
//   largest values and 3e-10 m/s against the bound of 5.3e-9 m/s (the same
//   at 2 and 3 ranks); the run with 149 broken bars of 0.3 m/s exceeds
//   these bounds (1e-8 in the displacements: a crack forming amplifies any
//   difference), which is why the comparison stops before. The lattice band
//   alone is bit for bit the same on any number of ranks
//   (tests/mpi/dynamics_ranks_test.cc), two threads per rank give the same
//   bits as one, and so does the lattice stepped whole on every rank with
//   the far fields shared (HybridModel without set_communicator()).
// - momentum: a correction of random velocities conserves sum m v to 1e-13
//   of sum |m v| and leaves the constraint residual below 1e-12 of its
//   value before (each overlap's multipliers solved on one rank from the
//   gathered data, then gathered, each rank applies them to what it owns),
//   as on one rank
//   (tests/dealii/bridging_domain_test.cc).
// - patch test: a uniform strain of 1e-6 with lateral rollers stays at
//   rest: the largest speed after a step and after 200 steps is below 1e-4
//   of the trial speed the correction removed, as on one rank
//   (tests/dealii/bridging_domain_test.cc), for the 2D and the 3D far field.
#include <ldemfem/coupling/hybrid_model.h>
#include <ldemfem/fe/elastic_far_field.h>
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include "hybrid_states.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace ldemfem;
using coupling::HybridModel;
using coupling::HybridOptions;
using ldemfem_test::zero;
using time_integration::LatticeDynamics;

namespace
{
  constexpr double E = 75e9, rho = 2700, L = 0.005;

  int
  world_rank()
  {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank;
  }

  int
  world_size()
  {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }

  /// 16 x 32 modules, lattice band of 12 (three blocks of nodes, enough
  /// for three ranks), overlaps of 2; far fields of 12 modules, graded in
  /// 2D (hanging nodes).
  Parameters
  specimen(const unsigned int dim)
  {
    Parameters prm;
    prm.material.youngs_modulus      = E;
    prm.material.poissons_ratio      = 0.25;
    prm.material.density             = rho;
    prm.lattice.module_size          = L;
    prm.specimen.width               = 16 * L;
    prm.specimen.height              = 32 * L;
    prm.specimen.thickness           = L;
    prm.specimen.plane_strain        = true;
    prm.coupling.enabled             = true;
    prm.coupling.lattice_height      = 12 * L;
    prm.coupling.overlap_width       = 2 * L;
    prm.coupling.far_field_dimension = dim;
    return prm;
  }

  /// The band, its dynamics and the hybrid on @p comm; the lattice shared
  /// among the ranks of @p comm, or, if not @p share_lattice, stepped
  /// whole on every rank (replicated). Critical strains 0.8 to 1.2 times 1e-4
  /// (the same random numbers on every rank), limit strains 5 times those.
  struct Hybrid
  {
    Hybrid(const Parameters    &p,
           const MPI_Comm       comm,
           const unsigned int   n_threads,
           const HybridOptions &options       = HybridOptions(),
           const bool           share_lattice = true)
      : prm(p)
      , lat(coupling::HybridGeometry::from(prm).lattice_grid(),
            prm.material.poissons_ratio,
            prm.material.density)
      , dyn(lat, E, strengths(lat.n_bars(), 1.0), strengths(lat.n_bars(), 5.0))
    {
      dyn.set_n_threads(n_threads);
      if (share_lattice)
        dyn.set_communicator(comm);
      model = std::make_unique<HybridModel>(prm, dyn, options, comm);
    }

    static std::vector<double>
    strengths(const std::size_t n, const double factor)
    {
      std::mt19937_64                        rng(7);
      std::uniform_real_distribution<double> uni(0.8e-4, 1.2e-4);
      std::vector<double>                    eps(n);
      for (double &e : eps)
        e = factor * uni(rng);
      return eps;
    }

    Parameters                   prm;
    lattice::Lattice             lat;
    LatticeDynamics              dyn;
    std::unique_ptr<HybridModel> model;
  };

  /// What a run gives, as plain numbers (broadcast from rank 0).
  struct Outcome
  {
    /// Every 10th step: support force, grip force [N], external work,
    /// elastic, kinetic, damping, fracture energy and the coupling term [J].
    std::vector<double> history;
    /// The lattice's final displacements [m] and velocities [m/s].
    std::vector<double> displacement, velocity;
    /// FE cells, FE DOFs, bridged nodes, damaged and broken bars, and the
    /// time step [s].
    std::vector<double> counts;
    /// Every 10th step, with rotating grips: the platens' rotations [rad].
    std::vector<double> rotation;
  };
  constexpr unsigned int history_width = 8;

  /// 20 x 48 modules between frictionless platens (Grips/Lateral
  /// restraint = false), band 12, overlaps 2: in 2D each far field's outer
  /// face has five cells of 4 L, so its middle W/2 = 10 L is held by the
  /// constraint u_b = -u_a (fe::FaceSlip::sliding).
  Parameters
  frictionless_specimen()
  {
    Parameters prm              = specimen(2);
    prm.specimen.width          = 20 * L;
    prm.specimen.height         = 48 * L;
    prm.grips.lateral_restraint = GripParameters::LateralRestraint::none;
    return prm;
  }

  Outcome
  loaded_run(const MPI_Comm     comm,
             const unsigned int n_threads,
             const bool         share_lattice = true,
             const Parameters  &prm           = specimen(2),
             const double       rate          = 0.15)
  {
    Hybrid       h(prm, comm, n_threads, HybridOptions(), share_lattice);
    HybridModel &m  = *h.model;
    const double H  = h.prm.specimen.height;
    const double dt = 0.9 * 2.0 / m.max_frequency_bound();
    const double c  = 2.0 * 0.05 * M_PI * std::sqrt(E / rho) / (2 * H);
    m.set_time_step(dt, c);
    Outcome out;
    for (unsigned int n = 1; n <= 400; ++n)
    {
      m.step(rate * n * dt);
      const double f_support = m.lower_support_force();
      const double f_grip    = m.upper_grip_force();
      if (n % 10 == 0)
      {
        const coupling::HybridEnergies e = m.energy_parts();
        out.history.insert(out.history.end(),
                           {f_support,
                            f_grip,
                            e.lattice.external_work + e.fe.external_work,
                            e.lattice.elastic + e.fe.elastic,
                            e.lattice.kinetic + e.fe.kinetic,
                            e.lattice.damping + e.fe.damping,
                            e.lattice.fracture,
                            e.coupling});
        for (std::size_t p = 0; p < m.n_platens(); ++p)
          out.rotation.push_back(m.platen_rotation(p));
      }
    }
    h.dyn.gather_state();
    for (std::size_t i = 0; i < h.dyn.position.size(); ++i)
      out.displacement.push_back(h.dyn.position[i]
                                 - h.lat.reference_position[i]);
    out.velocity     = h.dyn.velocity;
    const auto &bars = h.dyn.bar_counts();
    out.counts       = {double(m.n_fe_cells()),
                        double(m.n_fe_dofs()),
                        double(m.n_bridged_nodes()),
                        double(bars.damaged),
                        double(bars.broken),
                        dt};
    // The constrained FE DOFs (hanging nodes and held middles), summed over
    // the ranks.
    double constrained = 0;
    for (unsigned int o = 0; o < 2; ++o)
      constrained += m.far_field(o).n_constrained_dofs();
    out.counts.push_back(dealii::Utilities::MPI::sum(constrained, comm));
    return out;
  }

  void
  broadcast(std::vector<double> &v)
  {
    unsigned long n = v.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, MPI_COMM_WORLD);
    v.resize(n);
    MPI_Bcast(v.data(), static_cast<int>(n), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }

  /// The specimen of specimen(2) between rotating grips (Grips/Type =
  /// rotating: both FE faces hinged platens, clamped).
  Parameters
  rotating_specimen()
  {
    Parameters prm = specimen(2);
    prm.grips.type = "rotating";
    return prm;
  }

  /// The loaded runs compared: 0 the default specimen at 0.15 m/s, 1 the
  /// frictionless one at 0.25 m/s, 2 the rotating one at 0.15 m/s.
  Outcome
  run_case(const unsigned int which, const MPI_Comm comm)
  {
    if (which == 1)
      return loaded_run(comm, 1, true, frictionless_specimen(), 0.25);
    if (which == 2)
      return loaded_run(comm, 1, true, rotating_specimen(), 0.15);
    return loaded_run(comm, 1);
  }

  /// The one-rank run of case @p which (run_case(); MPI_COMM_SELF on rank
  /// 0), on every rank.
  const Outcome &
  reference(const unsigned int which = 0)
  {
    static Outcome out[3];
    static bool    done[3] = {false, false, false};
    if (!done[which])
    {
      Outcome &o = out[which];
      if (world_rank() == 0)
        o = run_case(which, MPI_COMM_SELF);
      for (std::vector<double> *v :
           {&o.history, &o.displacement, &o.velocity, &o.counts, &o.rotation})
        broadcast(*v);
      done[which] = true;
    }
    return out[which];
  }

  /// max_i |a_i - b_i| over the entries k, k + stride, ... divided by
  /// max_i |a_i| over the entries j, j + stride, ... (j = k by default).
  double
  relative_difference(const std::vector<double> &a,
                      const std::vector<double> &b,
                      const std::size_t          k      = 0,
                      const std::size_t          stride = 1,
                      const std::size_t          j      = -1)
  {
    double difference = 0, scale = 0;
    for (std::size_t i = k; i < a.size(); i += stride)
      difference = std::max(difference, std::abs(a[i] - b[i]));
    for (std::size_t i = (j == std::size_t(-1) ? k : j); i < a.size();
         i += stride)
      scale = std::max(scale, std::abs(a[i]));
    return scale > 0 ? difference / scale : difference;
  }

} // namespace

TEST(HybridRanks, CountsAreThoseOfOneRank)
{
  const Outcome &one  = reference();
  const Outcome  many = loaded_run(MPI_COMM_WORLD, 1);
  ASSERT_EQ(many.counts.size(), one.counts.size());
  if (world_rank() == 0)
    std::printf("%d ranks: %.0f FE cells, %.0f FE DOFs, %.0f bridged nodes, "
                "%.0f damaged and %.0f broken bars after 400 steps\n",
                world_size(),
                many.counts[0],
                many.counts[1],
                many.counts[2],
                many.counts[3],
                many.counts[4]);
  for (std::size_t k = 0; k < one.counts.size(); ++k)
    EXPECT_EQ(many.counts[k], one.counts[k]) << "count " << k;
  // The run must reach the softening branch of some bars (and break none:
  // see the file header).
  EXPECT_GT(one.counts[3], 100.0);
  EXPECT_EQ(one.counts[4], 0.0);
}

TEST(HybridRanks, LoadedRunEqualsOneRankToRoundOff)
{
  const Outcome &one  = reference();
  const Outcome  many = loaded_run(MPI_COMM_WORLD, 1);
  ASSERT_EQ(many.history.size(), one.history.size());
  ASSERT_EQ(many.displacement.size(), one.displacement.size());
  constexpr double bound                = 1e-10;
  const char      *names[history_width] = {"support force",
                                           "grip force",
                                           "external work",
                                           "elastic energy",
                                           "kinetic energy",
                                           "damping energy",
                                           "fracture energy",
                                           "coupling energy"};
  for (unsigned int k = 0; k < history_width; ++k)
  {
    // The coupling term is itself of the size of round-off (the constraint
    // forces do no work on motions that satisfy the constraint): against
    // the external work.
    const double d = relative_difference(
      one.history, many.history, k, history_width, k == 7 ? 2 : k);
    if (world_rank() == 0)
      std::printf("%d ranks: %-16s differs by %.2e of its largest value%s\n",
                  world_size(),
                  names[k],
                  d,
                  k == history_width - 1 ? " (of the external work)" : "");
    EXPECT_LE(d, bound) << names[k];
  }
  const double du = relative_difference(one.displacement, many.displacement);
  double       dv = 0, largest_position = 0;
  for (std::size_t i = 0; i < one.velocity.size(); ++i)
    dv = std::max(dv, std::abs(one.velocity[i] - many.velocity[i]));
  {
    const Hybrid h(specimen(2), MPI_COMM_SELF, 1);
    for (const double x : h.lat.reference_position)
      largest_position = std::max(largest_position, std::abs(x));
  }
  const double dt       = one.counts[5];
  const double dv_bound = 100 * DBL_EPSILON * largest_position / dt;
  if (world_rank() == 0)
    std::printf("%d ranks: lattice displacements differ by %.2e of the "
                "largest, velocities by %.2e m/s (bound 100 eps |x|/dt = "
                "%.2e m/s)\n",
                world_size(),
                du,
                dv,
                dv_bound);
  EXPECT_LE(du, bound);
  EXPECT_LE(dv, dv_bound);
}

TEST(HybridRanks, FrictionlessGripsEqualOneRankToRoundOff)
{
  // The same comparison between frictionless platens (the FE faces slide in
  // x, their middles held by u_b = -u_a across the ranks' partitions).
  const Outcome &one  = reference(1);
  const Outcome  many = run_case(1, MPI_COMM_WORLD);
  ASSERT_EQ(many.counts.size(), one.counts.size());
  for (std::size_t k = 0; k < one.counts.size(); ++k)
    EXPECT_EQ(many.counts[k], one.counts[k]) << "count " << k;
  ASSERT_EQ(many.history.size(), one.history.size());
  double worst = 0;
  for (unsigned int k = 0; k < history_width; ++k)
    worst = std::max(worst,
                     relative_difference(one.history,
                                         many.history,
                                         k,
                                         history_width,
                                         k == 7 ? 2 : k));
  const double du = relative_difference(one.displacement, many.displacement);
  if (world_rank() == 0)
    std::printf("%d ranks, frictionless grips: %.0f damaged bars, %.0f "
                "constrained FE DOFs; forces and energies differ by at most "
                "%.2e of their largest values, lattice displacements by "
                "%.2e\n",
                world_size(),
                many.counts[3],
                many.counts[6],
                worst,
                du);
  EXPECT_GT(one.counts[3], 100.0);
  EXPECT_LE(worst, 1e-10);
  EXPECT_LE(du, 1e-10);

  // The held middles: one constrained DOF more per far field than with
  // clamped faces.
  Parameters clamped = frictionless_specimen();
  clamped.grips.lateral_restraint
    = GripParameters::LateralRestraint::both_faces;
  const Hybrid h(clamped, MPI_COMM_WORLD, 1);
  double       n = 0;
  for (unsigned int o = 0; o < 2; ++o)
    n += h.model->far_field(o).n_constrained_dofs();
  EXPECT_EQ(one.counts[6], dealii::Utilities::MPI::sum(n, MPI_COMM_WORLD) + 2);
}

TEST(HybridRanks, RotatingGripsEqualOneRankToRoundOff)
{
  // The loaded run between rotating grips (the FE faces hinged platens,
  // their moments summed over the ranks): the same counts, the histories
  // within 1e-10 of their largest values. The rotations grow from round-off
  // as the damage turns asymmetric, driven by a moment that is the small
  // difference of the face's opposite lever arms (|sum r f| << sum |r f|),
  // so a unit of round-off in the forces is a rotation of order eps times
  // the grip's displacement over the width, not eps times the rotation:
  // they are held to 1e-10 of U / W (U the final grip displacement).
  const Outcome &one  = reference(2);
  const Outcome  many = run_case(2, MPI_COMM_WORLD);
  ASSERT_EQ(many.counts.size(), one.counts.size());
  for (std::size_t k = 0; k < one.counts.size(); ++k)
    EXPECT_EQ(many.counts[k], one.counts[k]) << "count " << k;
  ASSERT_EQ(many.history.size(), one.history.size());
  ASSERT_EQ(many.rotation.size(), one.history.size() / history_width * 2);
  ASSERT_EQ(many.rotation.size(), one.rotation.size());
  double worst = 0;
  for (unsigned int k = 0; k < history_width; ++k)
    worst = std::max(worst,
                     relative_difference(one.history,
                                         many.history,
                                         k,
                                         history_width,
                                         k == 7 ? 2 : k));
  double dr = 0;
  for (std::size_t i = 0; i < one.rotation.size(); ++i)
    dr = std::max(dr, std::abs(one.rotation[i] - many.rotation[i]));
  const double U = 0.15 * 400 * one.counts[5];
  dr /= U / rotating_specimen().specimen.width;
  const double du = relative_difference(one.displacement, many.displacement);
  double       largest = 0;
  for (const double r : one.rotation)
    largest = std::max(largest, std::abs(r));
  if (world_rank() == 0)
    std::printf("%d ranks, rotating grips: %.0f damaged bars, largest "
                "rotation %.2e rad; forces and energies differ by at most "
                "%.2e of their largest values, rotations by %.2e of U / W, "
                "lattice displacements by %.2e\n",
                world_size(),
                many.counts[3],
                largest,
                worst,
                dr,
                du);
  EXPECT_GT(largest, 0.0);
  EXPECT_LE(worst, 1e-10);
  EXPECT_LE(dr, 1e-10);
  EXPECT_LE(du, 1e-10);
}

TEST(HybridRanks, SlidingFarFieldIsInUniaxialStress)
{
  // A far field alone between sliding faces (fe::FaceSlip::sliding) on
  // the ranks of MPI_COMM_WORLD, in the static state of uniaxial stress
  // (tests/dealii/fe_sliding_faces_test.cc: u_x = -(C12 / C11) eps (x - W/2),
  // u_y = eps y): no force on any free DOF, the reaction of the closed form,
  // the x-DOFs held where one rank holds them, and the state stays at rest
  // when stepped. 2D: 24 L wide, its lower face of three cells of 8 L, the
  // middle held by the constraint u_b = -u_a; 3D: 4 L wide, the middle a
  // node.
  for (const unsigned int dim : {2u, 3u})
  {
    fe::FarFieldSettings s;
    s.width          = (dim == 2 ? 24 : 4) * L;
    s.thickness      = L;
    s.y_top          = (dim == 2 ? 40 : 14) * L;
    s.cell_size      = L;
    s.fine_bottom    = (dim == 2 ? 36 : 5) * L;
    s.fine_top       = (dim == 2 ? 40 : 8) * L;
    s.growth         = 1.5;
    s.youngs_modulus = E;
    s.poissons_ratio = 0.25;
    s.density        = rho;
    s.bottom         = fe::FaceLoad::fixed;
    s.top            = fe::FaceLoad::driven;
    s.bottom_slip    = fe::FaceSlip::sliding;
    s.top_slip       = fe::FaceSlip::sliding;
    std::unique_ptr<fe::FarField> f;
    if (dim == 2)
      f = std::make_unique<fe::ElasticFarField<2>>(s, MPI_COMM_WORLD);
    else
      f = std::make_unique<fe::ElasticFarField<3>>(s, MPI_COMM_WORLD);
    const double H = s.y_top, e = 1e-4;
    const auto   c = lattice::effective_cubic_stiffness(0.25);
    const double k = E * (c[0] - c[1] * c[1] / c[0]) * s.width * L / H;
    f->set_state(
      [&](const std::array<double, 3> &x)
      {
        return std::array<double, 3>{
          {-c[1] / c[0] * e * (x[0] - 0.5 * s.width), e * x[1], 0.0}};
      },
      zero,
      e * H);
    const double reaction = f->face_force(fe::Face::bottom, 1);
    double       largest  = 0;
    for (std::size_t i = 0; i < f->inverse_mass.size(); ++i)
      if (f->dof_kind(i) == time_integration::DofKind::free)
        largest = std::max(largest, std::abs(f->force.begin()[i]));
    largest = dealii::Utilities::MPI::max(largest, MPI_COMM_WORLD);
    std::array<double, 2> held{{0, 0}};
    for (unsigned int face = 0; face < 2; ++face)
    {
      for (const std::size_t i :
           f->face_dof_indices(face == 0 ? fe::Face::bottom : fe::Face::top, 0))
        held[face] += f->dof_kind(i) == time_integration::DofKind::fixed;
      held[face] = dealii::Utilities::MPI::sum(held[face], MPI_COMM_WORLD);
    }
    f->set_time_step(0.9 * 2.0 / f->max_frequency_bound(), 0.0);
    for (int n = 0; n < 100; ++n)
      f->step(e * H);
    double speed = 0;
    for (std::size_t i = 0; i < f->inverse_mass.size(); ++i)
      speed = std::max(speed, std::abs(f->velocity.begin()[i]));
    speed              = dealii::Utilities::MPI::max(speed, MPI_COMM_WORLD);
    const double scale = e * std::sqrt(E / rho); // e c
    if (world_rank() == 0)
      std::printf("%d ranks, %uD sliding far field: reaction / (k u) - 1 = "
                  "%.1e, largest free force %.1e of the reaction, x held at "
                  "%.0f and %.0f face DOFs, largest speed after 100 steps "
                  "%.1e of e c\n",
                  world_size(),
                  dim,
                  reaction / (k * e * H) - 1,
                  largest / reaction,
                  held[0],
                  held[1],
                  speed / scale);
    EXPECT_NEAR(reaction / (k * e * H), 1.0, 1e-10);
    EXPECT_LT(largest, 1e-10 * reaction);
    EXPECT_EQ(held[0], dim == 2 ? 0.0 : 2.0); // 2D: the constraint
    EXPECT_EQ(held[1], dim == 2 ? 1.0 : 2.0);
    EXPECT_LT(speed, 1e-9 * scale);
  }
}

TEST(HybridRanks, TwoThreadsPerRankGiveTheSameBits)
{
  const Outcome one_thread  = loaded_run(MPI_COMM_WORLD, 1);
  const Outcome two_threads = loaded_run(MPI_COMM_WORLD, 2);
  EXPECT_EQ(one_thread.history, two_threads.history);
  EXPECT_EQ(one_thread.displacement, two_threads.displacement);
  EXPECT_EQ(one_thread.velocity, two_threads.velocity);
}

TEST(HybridRanks, ReplicatedLatticeGivesTheSameBits)
{
  // The far fields shared, the lattice stepped whole on every rank (no
  // LatticeDynamics::set_communicator()): the lattice's arithmetic does not
  // depend on the partition and the gathers are copies.
  const Outcome shared     = loaded_run(MPI_COMM_WORLD, 1);
  const Outcome replicated = loaded_run(MPI_COMM_WORLD, 1, false);
  EXPECT_EQ(shared.history, replicated.history);
  EXPECT_EQ(shared.displacement, replicated.displacement);
  EXPECT_EQ(shared.velocity, replicated.velocity);
}

TEST(HybridRanks, CorrectionConservesMomentum)
{
  for (const unsigned int dim : {2u, 3u})
  {
    Hybrid       h(specimen(dim), MPI_COMM_WORLD, 1);
    HybridModel &m = *h.model;
    // Velocities that depend on the position only, so the same on any
    // number of ranks.
    m.set_state(
      zero,
      [](const std::array<double, 3> &x)
      {
        return std::array<double, 3>{{std::sin(1e3 * x[0] + 3e2 * x[1]),
                                      std::cos(7e2 * x[0] - 5e2 * x[1]),
                                      0.0}};
      },
      0.0);
    const auto c = ldemfem_test::velocity_correction(m, h.dyn, MPI_COMM_WORLD);
    const std::string label
      = std::to_string(world_size()) + " ranks, " + std::to_string(dim) + "D";
    c.print(label.c_str());
    for (unsigned int d = 0; d < 3; ++d)
      EXPECT_NEAR(c.after[d], c.before[d], 1e-13 * c.scale)
        << "component " << d;
    EXPECT_GT(c.residual_before, 0.1);
    EXPECT_GT(c.removed, 0.0);
    EXPECT_LT(c.residual_after, 1e-12 * c.residual_before);
  }
}

TEST(HybridRanks, UniformStrainStaysAtRest)
{
  for (const unsigned int dim : {2u, 3u})
  {
    HybridOptions options;
    options.lateral_rollers = true;
    Hybrid       h(specimen(dim), MPI_COMM_WORLD, 1, options);
    HybridModel &m = *h.model;
    const double e = 1e-6, H = h.prm.specimen.height;
    ldemfem_test::set_uniform_strain(m, e, H);
    m.set_time_step(0.9 * 2.0 / m.max_frequency_bound(), 0.0);
    m.step(e * H);
    const double trial     = m.last_lattice_correction();
    const double after_one = m.max_speed();
    for (int n = 1; n < 200; ++n)
      m.step(e * H);
    const double after_200 = m.max_speed();
    if (world_rank() == 0)
      std::printf(
        "%d ranks, %uD: trial speed corrected %.3e m/s, largest speed "
        "after 1 step %.3e m/s (ratio %.2e), after 200 steps %.3e "
        "m/s\n",
        world_size(),
        dim,
        trial,
        after_one,
        after_one / trial,
        after_200);
    EXPECT_GT(trial, 1e-3 * e * std::sqrt(E / rho));
    EXPECT_LT(after_one, 1e-4 * trial);
    EXPECT_LT(after_200, 1e-4 * trial);
  }
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  // One report: rank 0's (every rank checks the same things).
  if (world_rank() != 0)
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
      ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  const int result = RUN_ALL_TESTS();
  return dealii::Utilities::MPI::max(result, MPI_COMM_WORLD);
}
