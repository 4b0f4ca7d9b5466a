#include <ldemfem/constitutive/bilinear_law.h>
#include <ldemfem/core/far_field_calibration.h>
#include <ldemfem/core/run_schedule.h>
#include <ldemfem/loading/displacement_history.h>
#include <ldemfem/model/model.h>
#include <ldemfem/output/files.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace ldemfem
{
  namespace
  {
    /// The calibration's loading rate over the run's.
    constexpr double calibration_rate_fraction = 0.1;

    /// @p prm for the calibration specimen.
    Parameters
    calibration_parameters(const Parameters &prm)
    {
      Parameters   cal            = prm;
      const double b              = prm.coupling.calibration_size;
      cal.coupling.enabled        = false;
      cal.specimen.shape          = SpecimenParameters::Shape::prism;
      cal.specimen.width          = b;
      cal.specimen.height         = b;
      cal.grips.type              = "fixed";
      cal.grips.held_depth        = 0.0;
      cal.grips.lateral_restraint = GripParameters::LateralRestraint::none;
      cal.loading.control         = LoadingParameters::Control::constant_rate;
      cal.loading.final_displacement = 0.0;
      cal.loading.ramp_time          = 0.0;
      cal.loading.displacement_rate  = grip_rate(cal);
      // Samples at the automatic interval, whatever the run's own.
      cal.output.curve_interval = 0;
      // A tenth of the run's rate: at the run's own rate the first bars
      // are damaged within the first period of the slowest axial mode,
      // while the ramp's ringing still shows in the support's stress (the
      // secant of the first damaged samples read d = 0.01-0.05 of it).
      cal.loading.displacement_rate *= calibration_rate_fraction;
      return cal;
    }

    /**
     * The modulus [Pa] of the far field in the calibration's uniaxial
     * stress along y: the lattice's cubic tensor with \f$\sigma_{xx} = 0\f$
     * and, in plane strain, \f$\varepsilon_{zz} = 0\f$ (\f$C_{11} -
     * C_{12}^2 / C_{11}\f$), else \f$\sigma_{zz} = 0\f$ (\f$C_{11} - 2
     * C_{12}^2 / (C_{11} + C_{12})\f$).
     */
    double
    uniaxial_modulus(const Parameters &prm)
    {
      const std::array<double, 3> c
        = lattice::effective_cubic_stiffness(prm.material.poissons_ratio);
      const double ratio = prm.specimen.plane_strain
                             ? c[0] - c[1] * c[1] / c[0]
                             : c[0] - 2.0 * c[1] * c[1] / (c[0] + c[1]);
      return prm.material.youngs_modulus * ratio;
    }

    /// The nodes whose reference y is the module row nearest @p y.
    std::vector<std::uint32_t>
    gauge_nodes(const lattice::Lattice &lattice,
                const double            y,
                const double            module_size)
    {
      const double row = std::round(y / module_size) * module_size;
      std::vector<std::uint32_t> nodes;
      for (std::size_t n = 0; n < lattice.n_nodes(); ++n)
        if (std::abs(lattice.reference_position[3 * n + 1] - row)
            < 1e-9 * module_size)
          nodes.push_back(static_cast<std::uint32_t>(n));
      return nodes;
    }
  } // namespace

  FarFieldCalibration
  calibrate_far_field(const Parameters &prm, MPI_Comm communicator)
  {
    const Parameters              cal   = calibration_parameters(prm);
    const double                  b     = cal.specimen.height;
    const double                  L     = cal.lattice.module_size;
    std::unique_ptr<model::Model> model = model::make_model(cal, communicator);
    time_integration::LatticeDynamics &dyn = model->dynamics();

    // The run's own time step, damping, ramp, sampling and safety stop
    // (the simulator's, core/run_schedule.h).
    const double time_step
      = stable_time_step(cal, model->max_frequency_bound());
    model->set_time_step(time_step, damping_coefficient(cal));
    const double                       rate = grip_rate(cal);
    const loading::DisplacementHistory history(rate, ramp_time(cal));
    const double                       eps_p
      = constitutive::critical_strain(cal.material.mean_fracture_energy,
                                      cal.material.characteristic_length,
                                      cal.material.youngs_modulus);
    const std::size_t interval = curve_interval(cal, eps_p, rate, time_step);
    const double      u_limit
      = displacement_limit(cal, eps_p, model->lattice().module_area.phi);

    const std::vector<std::uint32_t> lower
      = gauge_nodes(model->lattice(), 0.25 * b, L);
    const std::vector<std::uint32_t> upper
      = gauge_nodes(model->lattice(), 0.75 * b, L);
    if (lower.empty() || upper.empty()
        || !(model->lattice().reference_position[3 * upper[0] + 1]
             > model->lattice().reference_position[3 * lower[0] + 1]))
      throw std::runtime_error("far-field calibration: Coupling/Calibration "
                               "size is too small for a gauge");
    const double gauge_length
      = model->lattice().reference_position[3 * upper[0] + 1]
        - model->lattice().reference_position[3 * lower[0] + 1];
    const auto mean_uy = [&](const std::vector<std::uint32_t> &nodes)
    {
      double sum = 0.0;
      for (const std::uint32_t n : nodes)
        sum += dyn.position[3 * n + 1]
               - model->lattice().reference_position[3 * n + 1];
      return sum / nodes.size();
    };

    FarFieldCalibration out;
    out.size    = b;
    double peak = 0.0;
    for (std::size_t step = 1;; ++step)
    {
      const double u = history.displacement(step * time_step);
      model->step(u);
      if (step % interval != 0)
        continue;
      dyn.gather_state(); // every rank's nodes current (collective)
      const double stress = model->support_stress();
      const auto   counts = dyn.bar_counts();
      out.strain.push_back((mean_uy(upper) - mean_uy(lower)) / gauge_length);
      out.stress.push_back(stress);
      out.damaged_bars.push_back(
        static_cast<std::size_t>(counts.damaged + counts.broken));
      if (stress > peak)
      {
        peak            = stress;
        out.peak_sample = out.stress.size() - 1;
      }
      if ((counts.broken > 0 && stress < 0.95 * peak) || u > u_limit)
        break;
    }
    if (out.peak_sample + 1 == out.stress.size())
      throw std::runtime_error(
        "far-field calibration: the specimen did not pass its peak");

    // The gauge's modulus from the elastic samples (no bar damaged yet),
    // a check of E0.
    std::size_t n_elastic = 0;
    while (n_elastic < out.strain.size() && out.damaged_bars[n_elastic] == 0)
      ++n_elastic;
    if (n_elastic == 0)
      throw std::runtime_error("far-field calibration: bars were damaged "
                               "before the first sample");
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t i = 0; i < n_elastic; ++i)
      if (out.strain[i] >= 0.1 * out.strain[n_elastic - 1])
      {
        sxy += out.stress[i] * out.strain[i];
        sxx += out.strain[i] * out.strain[i];
      }
    out.gauge_modulus   = sxy / sxx;
    out.initial_modulus = uniaxial_modulus(cal);

    // Elastic up to the last sample before the first damage (d = 0 there,
    // whatever the samples' inertia), then the samples to the peak.
    std::vector<double> strain{out.strain[n_elastic - 1]},
      stress{out.initial_modulus * out.strain[n_elastic - 1]};
    for (std::size_t i = n_elastic; i <= out.peak_sample; ++i)
    {
      strain.push_back(out.strain[i]);
      stress.push_back(out.stress[i]);
    }
    out.curve = constitutive::DamageCurve::from_secant(strain,
                                                       stress,
                                                       out.initial_modulus);
    return out;
  }

  void
  write_far_field_calibration(const FarFieldCalibration &calibration,
                              const std::string         &directory)
  {
    output::create_directory(directory);
    std::ostringstream law;
    law << std::setprecision(17) << "strain,damage\n";
    for (std::size_t i = 0; i < calibration.curve.strains().size(); ++i)
      law << calibration.curve.strains()[i] << ','
          << calibration.curve.damages()[i] << '\n';
    output::write_file_atomically(directory + "/far-field-law.csv", law.str());

    std::ostringstream samples;
    samples << std::setprecision(17)
            << "strain,stress_pa,damaged_bars,secant_damage\n";
    for (std::size_t i = 0; i < calibration.strain.size(); ++i)
      samples << calibration.strain[i] << ',' << calibration.stress[i] << ','
              << calibration.damaged_bars[i] << ','
              << (calibration.strain[i] > 0
                    ? 1.0
                        - calibration.stress[i]
                            / (calibration.initial_modulus
                               * calibration.strain[i])
                    : 0.0)
              << '\n';
    output::write_file_atomically(directory + "/far-field-calibration.csv",
                                  samples.str());
  }
} // namespace ldemfem
