// Hybrid against full lattice to failure: one specimen, one seed, one
// variant per run; prints the peak stress, the displacement at the peak, the
// energy balance and where the bars are damaged / broken (per module row).
//
//   compare lattice|lattice-held|hybrid N SEED [BAND OVERLAP] [--strain-rate R]
//
// lattice: clamped grips on the face nodes (Grips/Held depth = 0);
// lattice-held: the grips also hold the first row of module centres
// (Held depth = L/2); hybrid: coupling::HybridModel with a lattice band of
// BAND modules and overlaps of OVERLAP modules. Everything else is the
// default of the parameter structs (granite, L = 5 mm, b = N L, one module
// thick, plane strain, the default loading unless --strain-rate R [1/s] is
// given, a ramp of four wave transits, damping ratio 0.05), as the simulator
// does it. It uses only the public API of doc/hybrid.md section 5 and stands
// in until the simulator runs the hybrid from `subsection Coupling`.
#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/coupling/hybrid_model.h>
#include <ldemfem/lattice/lattice.h>
#include <ldemfem/loading/displacement_history.h>
#include <ldemfem/loading/grips.h>
#include <ldemfem/random/weibull_field.h>
#include <ldemfem/time_integration/lattice_dynamics.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

using namespace ldemfem;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (argc < 4)
  {
    std::fprintf(stderr,
                 "usage: compare lattice|lattice-held|hybrid N SEED [BAND "
                 "OVERLAP] [--strain-rate R]\n");
    return 1;
  }
  const std::string  variant = argv[1];
  const bool         hybrid  = variant == "hybrid";
  const unsigned int n       = std::atoi(argv[2]);
  const unsigned int seed    = std::atoi(argv[3]);
  Parameters         prm;
  const double       L = prm.lattice.module_size;
  prm.specimen.width = prm.specimen.height = n * L;
  prm.specimen.thickness                   = L;
  prm.random_seed                          = seed;
  int next                                 = 4;
  if (hybrid)
  {
    if (argc < 6)
      return std::fprintf(stderr, "hybrid needs BAND OVERLAP\n"), 1;
    prm.coupling.enabled        = true;
    prm.coupling.lattice_height = std::atoi(argv[4]) * L;
    prm.coupling.overlap_width  = std::atoi(argv[5]) * L;
    next                        = 6;
  }
  if (argc > next + 1 && std::string(argv[next]) == "--strain-rate")
  {
    prm.loading.displacement_rate = 0;
    prm.loading.strain_rate       = std::atof(argv[next + 1]);
  }
  const MaterialParameters &m = prm.material;

  lattice::ModuleGrid grid;
  grid.n_x = grid.n_y = n;
  grid.n_z            = 1;
  grid.module_size    = L;
  if (hybrid)
    grid = coupling::HybridGeometry::from(prm).lattice_grid();
  const lattice::Lattice lat(grid, m.poissons_ratio, m.density);
  const std::size_t      nb = lat.n_bars();
  std::vector<double>    gf(nb), eps_p(nb), eps_r(nb);
  random::sample_field(random::WeibullDistribution::from_mean_cv(
                         m.mean_fracture_energy, m.fracture_energy_cv),
                       seed,
                       0,
                       nb,
                       gf.data());
  for (std::size_t b = 0; b < nb; ++b)
  {
    eps_p[b] = constitutive::critical_strain(gf[b],
                                             m.characteristic_length,
                                             m.youngs_modulus);
    eps_r[b] = eps_p[b]
               * constitutive::limit_strain_ratio(m.characteristic_length,
                                                  lat.module_area.phi,
                                                  lat.rest_length[b]);
  }
  time_integration::LatticeDynamics dyn(lat, m.youngs_modulus, eps_p, eps_r);
  std::unique_ptr<coupling::HybridModel> model;
  loading::GripNodes                     grips;
  double                                 omega = 0;
  if (hybrid)
  {
    model = std::make_unique<coupling::HybridModel>(prm, dyn);
    omega = model->max_frequency_bound();
  }
  else
  {
    grips = loading::apply_fixed_grips(
      lat, variant == "lattice-held" ? 0.5 * L : 0.0, true, dyn);
    omega = dyn.max_frequency_bound();
  }
  const double H = n * L, A = n * L * L;
  const double c  = std::sqrt(m.youngs_modulus / m.density);
  const double dt = prm.time_integration.time_step_factor * 2 / omega;
  const double damping
    = 2 * prm.time_integration.damping_ratio * M_PI * c / (2 * H);
  if (hybrid)
    model->set_time_step(dt, damping);
  else
    dyn.set_time_step(dt, damping);
  // The simulator's loading: Loading/Displacement rate, or Strain rate
  // times the height; a ramp of four wave transits.
  const double                       rate = prm.loading.displacement_rate > 0
                                              ? prm.loading.displacement_rate
                                              : prm.loading.strain_rate * H;
  const loading::DisplacementHistory history(
    rate, prm.loading.ramp_time > 0 ? prm.loading.ramp_time : 4 * H / c);

  double      peak = 0, u_peak = 0;
  std::size_t s = 0;
  for (;;)
  {
    const double u = history.displacement(++s * dt);
    double       force;
    if (hybrid)
    {
      model->step(u);
      force = model->lower_support_force();
    }
    else
    {
      dyn.step(u);
      force = dyn.bar_force_sum(grips.lower, 1);
    }
    const double stress = force / A;
    if (stress > peak)
    {
      peak   = stress;
      u_peak = u;
    }
    if ((dyn.bar_counts().broken > 0 && stress < 0.02 * peak)
        || u > 20 * u_peak + 1e-3)
      break;
  }
  const auto e = hybrid ? model->energies() : dyn.energies();
  std::printf("%s b %.3f m seed %u: sigma_p %.4g MPa, delta_c %.4g um, %zu "
              "steps, broken %zu, fracture %.4g J, W %.4g J, balance %.1e "
              "of W\n",
              variant.c_str(),
              H,
              seed,
              peak * 1e-6,
              u_peak * 1e6,
              s,
              dyn.bar_counts().broken,
              e.fracture,
              e.external_work,
              e.balance_error() / e.external_work);
  // Damaged / broken bars per module row of the specimen.
  const double y0
    = hybrid ? coupling::HybridGeometry::from(prm).lattice_bottom : 0.0;
  std::vector<int> damaged(n, 0), broken(n, 0);
  for (std::size_t b = 0; b < nb; ++b)
  {
    const double y
      = 0.5
          * (lat.reference_position[3 * lat.bar_nodes[2 * b] + 1]
             + lat.reference_position[3 * lat.bar_nodes[2 * b + 1] + 1])
        + y0;
    const int row = std::min<int>(n - 1, int(y / L));
    damaged[row] += dyn.kappa[b] > dyn.eps_p[b];
    broken[row] += dyn.kappa[b] >= dyn.eps_r[b];
  }
  std::printf("rows from the bottom, damaged/broken:");
  for (unsigned int r = 0; r < n; ++r)
    std::printf(" %d/%d", damaged[r], broken[r]);
  std::printf("\n");
}
