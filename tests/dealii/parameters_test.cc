/**
 * @file
 * Reading, printing, overriding and checking the parameters. The expected
 * defaults are those of doc/interface.md (the paper's granite, Table 6, on a
 * 10x10x1-module specimen of b = 0.05 m) and of parameters.h for the entries
 * doc/interface.md does not list. The minimum characteristic length follows
 * from doc/model.md §3: d_min = L phi / (2 c_A), c_A = 3/22; for nu = 0.25,
 * delta = 9/8, phi = 0.4, so d_min = 22 L / 15.
 */

#include <ldemfem/core/parameters.h>
#include <ldemfem/core/study.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  using ldemfem::InputError;
  using ldemfem::Parameters;

  /// A file in the temporary directory, removed at the end of the test.
  class TemporaryFile
  {
  public:
    TemporaryFile(const std::string &name, const std::string &contents)
      : path((std::filesystem::temp_directory_path()
              / ("ldemfem_parameters_test_" + name))
               .string())
    {
      std::ofstream(path) << contents;
    }
    ~TemporaryFile()
    {
      std::remove(path.c_str());
    }
    const std::string path;
  };

  /// The message of the InputError that @p f throws ("" if none).
  template <typename F>
  std::string
  input_error(F &&f)
  {
    try
    {
      f();
    }
    catch (const InputError &e)
    {
      return e.what();
    }
    return "";
  }

  /// read_parameters("", {assignment}); the message of its InputError.
  std::string
  set_error(const std::string &assignment)
  {
    return input_error([&] { ldemfem::read_parameters("", {assignment}); });
  }

  /// check_parameters(prm); the message of its InputError.
  std::string
  check_error(const Parameters &prm)
  {
    return input_error([&] { ldemfem::check_parameters(prm); });
  }

  bool
  contains(const std::string &haystack, const std::string &needle)
  {
    return haystack.find(needle) != std::string::npos;
  }

  void
  expect_equal(const Parameters &a, const Parameters &b)
  {
    EXPECT_EQ(a.output_directory, b.output_directory);
    EXPECT_EQ(a.random_seed, b.random_seed);
    EXPECT_EQ(a.material.youngs_modulus, b.material.youngs_modulus);
    EXPECT_EQ(a.material.poissons_ratio, b.material.poissons_ratio);
    EXPECT_EQ(a.material.density, b.material.density);
    EXPECT_EQ(a.material.mean_fracture_energy, b.material.mean_fracture_energy);
    EXPECT_EQ(a.material.fracture_energy_cv, b.material.fracture_energy_cv);
    EXPECT_EQ(a.material.characteristic_length,
              b.material.characteristic_length);
    EXPECT_EQ(a.material.correlation_length, b.material.correlation_length);
    EXPECT_EQ(a.lattice.module_size, b.lattice.module_size);
    EXPECT_EQ(a.specimen.shape, b.specimen.shape);
    EXPECT_EQ(a.specimen.width, b.specimen.width);
    EXPECT_EQ(a.specimen.height, b.specimen.height);
    EXPECT_EQ(a.specimen.thickness, b.specimen.thickness);
    EXPECT_EQ(a.specimen.plane_strain, b.specimen.plane_strain);
    EXPECT_EQ(a.loading.displacement_rate, b.loading.displacement_rate);
    EXPECT_EQ(a.loading.strain_rate, b.loading.strain_rate);
    EXPECT_EQ(a.loading.final_displacement, b.loading.final_displacement);
    EXPECT_EQ(a.loading.ramp_time, b.loading.ramp_time);
    EXPECT_EQ(a.loading.control, b.loading.control);
    EXPECT_EQ(a.loading.hold_kinetic_fraction, b.loading.hold_kinetic_fraction);
    EXPECT_EQ(a.grips.type, b.grips.type);
    EXPECT_EQ(a.grips.held_depth, b.grips.held_depth);
    EXPECT_EQ(a.grips.platen_links, b.grips.platen_links);
    EXPECT_EQ(a.grips.lateral_restraint, b.grips.lateral_restraint);
    EXPECT_EQ(a.time_integration.time_step_factor,
              b.time_integration.time_step_factor);
    EXPECT_EQ(a.time_integration.damping_ratio,
              b.time_integration.damping_ratio);
    EXPECT_EQ(a.coupling.enabled, b.coupling.enabled);
    EXPECT_EQ(a.coupling.lattice_height, b.coupling.lattice_height);
    EXPECT_EQ(a.coupling.overlap_width, b.coupling.overlap_width);
    EXPECT_EQ(a.study.sizes, b.study.sizes);
    EXPECT_EQ(a.study.realizations, b.study.realizations);
    EXPECT_EQ(a.output.curve_interval, b.output.curve_interval);
    EXPECT_EQ(a.output.progress_interval, b.output.progress_interval);
  }
} // namespace

// doc/interface.md §2, "Parameter file".
TEST(Parameters, DefaultsAreThoseOfTheInterface)
{
  const Parameters prm = ldemfem::read_parameters("", {});
  EXPECT_EQ(prm.output_directory, "ldemfem-output");
  EXPECT_EQ(prm.random_seed, 1u);
  EXPECT_EQ(prm.material.youngs_modulus, 75e9);
  EXPECT_EQ(prm.material.poissons_ratio, 0.25);
  EXPECT_EQ(prm.material.density, 2700.0);
  EXPECT_EQ(prm.material.mean_fracture_energy, 1300.0);
  EXPECT_EQ(prm.material.fracture_energy_cv, 0.40);
  EXPECT_EQ(prm.material.characteristic_length, 1.465);
  EXPECT_EQ(prm.material.correlation_length, 0.0);
  EXPECT_EQ(prm.lattice.module_size, 0.005);
  EXPECT_EQ(prm.specimen.shape, ldemfem::SpecimenParameters::Shape::prism);
  EXPECT_EQ(prm.specimen.width, 0.05);
  EXPECT_EQ(prm.specimen.height, 0.05);
  EXPECT_EQ(prm.specimen.thickness, 0.005);
  EXPECT_TRUE(prm.specimen.plane_strain);
  EXPECT_EQ(prm.loading.final_displacement, 0.0);
  EXPECT_EQ(prm.grips.type, "fixed");
  EXPECT_FALSE(prm.coupling.enabled);
  // The hybrid's defaults agree with the full lattice (doc/hybrid.md
  // section 11): the calibrated damage law and the automatic band and
  // overlap (0).
  EXPECT_EQ(prm.coupling.far_field_law,
            ldemfem::CouplingParameters::FarFieldLaw::damage);
  EXPECT_EQ(prm.coupling.lattice_height, 0.0);
  EXPECT_EQ(prm.coupling.overlap_width, 0.0);
  EXPECT_EQ(prm.coupling.damage_curve, "");
  EXPECT_EQ(prm.coupling.calibration_size, 0.2);
  EXPECT_EQ(prm.coupling.damage_update_interval, 10u);
  EXPECT_EQ(prm.coupling.damage_tolerance, 0.002);
  EXPECT_TRUE(prm.study.sizes.empty());
  EXPECT_EQ(prm.study.realizations, 1u);
  expect_equal(prm, Parameters());
}

TEST(Parameters, PrintedParametersParseBack)
{
  std::ostringstream out;
  ldemfem::print_parameters(out);
  const std::string text = out.str();
  // Every entry with its documentation (unit) and pattern.
  EXPECT_TRUE(contains(text, "set Young's modulus"));
  EXPECT_TRUE(contains(text, "[Pa]"));
  EXPECT_TRUE(contains(text, "prism|dogbone"));
  EXPECT_TRUE(contains(text, "subsection Time integration"));
  EXPECT_TRUE(contains(text, "set Progress interval"));

  const TemporaryFile file("printed.prm", text);
  expect_equal(ldemfem::read_parameters(file.path, {}), Parameters());
}

TEST(Parameters, WrittenParametersParseBack)
{
  Parameters prm;
  prm.output_directory                  = "some/where";
  prm.random_seed                       = 17;
  prm.material.youngs_modulus           = 35.123456789e9;
  prm.material.poissons_ratio           = 0.2;
  prm.material.fracture_energy_cv       = 0.0;
  prm.material.characteristic_length    = 0.1234567891234;
  prm.specimen.width                    = 0.1;
  prm.specimen.plane_strain             = false;
  prm.loading.displacement_rate         = 0.02;
  prm.loading.final_displacement        = 1e-4;
  prm.time_integration.time_step_factor = 0.5;
  prm.study.sizes                       = {0.05, 0.1, 0.2};
  prm.study.realizations                = 3;
  prm.output.curve_interval             = 10;
  prm.grips.held_depth                  = 0.0025;
  prm.grips.platen_links                = false;
  ldemfem::check_parameters(prm);

  std::ostringstream out;
  ldemfem::write_parameters(prm, out);
  const TemporaryFile file("written.prm", out.str());
  expect_equal(ldemfem::read_parameters(file.path, {}), prm);
}

TEST(Parameters, DefaultPrmFileHasTheDefaults)
{
  expect_equal(ldemfem::read_parameters(LDEMFEM_SOURCE_DIR "/prms/default.prm",
                                        {}),
               Parameters());
}

TEST(Parameters, FileAndOverrides)
{
  const TemporaryFile file("overrides.prm",
                           "set Random seed = 5\n"
                           "subsection Material\n"
                           "  set Young's modulus = 35e9 # granite? no\n"
                           "  set Fracture energy CV = 0.1\n"
                           "end\n"
                           "subsection Study\n"
                           "  set Sizes = 0.05, 0.1\n"
                           "end\n");
  const Parameters    prm
    = ldemfem::read_parameters(file.path,
                               {"Material/Fracture energy CV=0.2",
                                "Material/Young's modulus=40e9",
                                "Output directory=a/b=c",
                                " Specimen / Shape = prism ",
                                "Study/Sizes=",
                                "Grips/Type=fixed",
                                "Loading/Control=constant rate",
                                "Time integration/Damping ratio=0"});
  EXPECT_EQ(prm.random_seed, 5u);
  EXPECT_EQ(prm.material.youngs_modulus, 40e9);
  EXPECT_EQ(prm.material.fracture_energy_cv, 0.2);
  EXPECT_EQ(prm.output_directory, "a/b=c");
  EXPECT_TRUE(prm.study.sizes.empty());
  EXPECT_EQ(prm.time_integration.damping_ratio, 0.0);

  // The last of several overrides of one entry wins.
  EXPECT_EQ(ldemfem::read_parameters(
              "", {"Study/Sizes=0.1,0.2", "Study/Sizes=0.05, 0.1, 0.15"})
              .study.sizes,
            (std::vector<double>{0.05, 0.1, 0.15}));
}

TEST(Parameters, BadOverridesAreRejected)
{
  std::string message = set_error("Material/Youngs modulus=1");
  EXPECT_TRUE(contains(message, "--set \"Material/Youngs modulus=1\""))
    << message;
  EXPECT_TRUE(contains(message, "unknown parameter")) << message;
  EXPECT_TRUE(contains(message, "Material/Young's modulus")) << message;

  message = set_error("Density=1");
  EXPECT_TRUE(contains(message, "unknown parameter \"Density\"")) << message;
  EXPECT_TRUE(contains(message, "Material/Density")) << message;

  message = set_error("Nope/Nothing=1");
  EXPECT_TRUE(contains(message, "unknown parameter \"Nope/Nothing\""))
    << message;

  message = set_error("Material/Density");
  EXPECT_TRUE(contains(message, "Subsection/Name=value")) << message;

  message = set_error("Material/Density=heavy");
  EXPECT_TRUE(contains(message, "Material/Density = heavy")) << message;
  EXPECT_TRUE(contains(message, "pattern")) << message;

  message = set_error("Specimen/Shape=cylinder");
  EXPECT_TRUE(contains(message, "Specimen/Shape = cylinder")) << message;

  message = set_error("Study/Sizes=0.05;0.1");
  EXPECT_TRUE(contains(message, "Study/Sizes")) << message;

  // A valid value that fails the checks.
  message = set_error("Material/Poisson's ratio=0.6");
  EXPECT_EQ(message,
            "--set \"Material/Poisson's ratio=0.6\": Material/Poisson's ratio "
            "= 0.6 is outside (0, 0.5)");
}

TEST(Parameters, BadFilesNameTheFileAndLine)
{
  std::string message = input_error(
    [] { ldemfem::read_parameters("/no/such/dir/input.prm", {}); });
  EXPECT_TRUE(contains(message, "/no/such/dir/input.prm")) << message;
  EXPECT_TRUE(contains(message, "does not exist")) << message;

  const TemporaryFile malformed("malformed.prm",
                                "# comment\n"
                                "subsection Material\n"
                                "  set Density = heavy\n"
                                "end\n");
  message = input_error([&] { ldemfem::read_parameters(malformed.path, {}); });
  EXPECT_TRUE(contains(message, malformed.path + ":3:")) << message;
  EXPECT_TRUE(contains(message, "Material/Density = heavy")) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;

  const TemporaryFile unknown("unknown.prm",
                              "subsection Material\n"
                              "  set Densty = 2700\n"
                              "end\n");
  message = input_error([&] { ldemfem::read_parameters(unknown.path, {}); });
  EXPECT_TRUE(contains(message, unknown.path + ":2:")) << message;
  EXPECT_TRUE(contains(message, "Material/Densty")) << message;
  EXPECT_TRUE(contains(message, "Material/Density")) << message;

  const TemporaryFile subsection("subsection.prm",
                                 "subsection Materials\n"
                                 "  set Density = 2700\n"
                                 "end\n");
  message = input_error([&] { ldemfem::read_parameters(subsection.path, {}); });
  EXPECT_TRUE(contains(message, subsection.path + ":1:")) << message;
  EXPECT_TRUE(contains(message, "Materials")) << message;

  const TemporaryFile range("range.prm",
                            "subsection Material\n"
                            "  set Poisson's ratio = 0.6\n"
                            "end\n");
  message = input_error([&] { ldemfem::read_parameters(range.path, {}); });
  EXPECT_EQ(message,
            range.path
              + ":2: Material/Poisson's ratio = 0.6 is outside (0, 0.5)");
  // A later override is named instead of the file.
  message = input_error(
    [&] {
      ldemfem::read_parameters(range.path, {"Material/Poisson's ratio=0.7"});
    });
  EXPECT_TRUE(contains(message, "--set")) << message;
}

TEST(Parameters, JsonFilesAreRead)
{
  const TemporaryFile file("input.json",
                           R"({"Material": {"Density": {"value": "2500"}},
                               "Random seed": {"value": "3"}})");
  const Parameters    prm = ldemfem::read_parameters(file.path, {});
  EXPECT_EQ(prm.material.density, 2500.0);
  EXPECT_EQ(prm.random_seed, 3u);
}

TEST(Parameters, ChecksNameTheParameter)
{
  Parameters prm;
  EXPECT_EQ(check_error(prm), "");

  prm                         = Parameters();
  prm.material.poissons_ratio = 0.6;
  EXPECT_EQ(check_error(prm),
            "Material/Poisson's ratio = 0.6 is outside (0, 0.5)");

  prm                 = Parameters();
  prm.specimen.width  = 0.0512;
  std::string message = check_error(prm);
  EXPECT_TRUE(contains(message, "Specimen/Width = 0.0512 m")) << message;
  EXPECT_TRUE(contains(message, "10.24 modules")) << message;

  prm                  = Parameters();
  prm.material.density = -1.0;
  message              = check_error(prm);
  EXPECT_TRUE(contains(message, "Material/Density = -1")) << message;

  // d_min = 22 L / 15 for nu = 0.25.
  prm                                = Parameters();
  prm.material.characteristic_length = 0.007;
  message                            = check_error(prm);
  EXPECT_TRUE(contains(message, "Material/Characteristic length = 0.007 m"))
    << message;
  EXPECT_TRUE(contains(message, "0.00733333")) << message;
  prm.material.characteristic_length = 22.0 * 0.005 / 15.0 * (1.0 + 1e-12);
  EXPECT_EQ(check_error(prm), "");

  prm                                   = Parameters();
  prm.time_integration.time_step_factor = 1.5;
  message                               = check_error(prm);
  EXPECT_TRUE(contains(message, "Time integration/Time step factor = 1.5"))
    << message;
  prm.time_integration.time_step_factor = 1.0;
  EXPECT_EQ(check_error(prm), "");

  // CV = 0 is allowed, CV > 2 is not.
  prm                             = Parameters();
  prm.material.fracture_energy_cv = 0.0;
  EXPECT_EQ(check_error(prm), "");
  prm.material.fracture_energy_cv = 2.5;
  EXPECT_TRUE(contains(check_error(prm), "Material/Fracture energy CV"));

  const auto expect_named = [](const Parameters &p, const std::string &name)
  {
    const std::string m = check_error(p);
    EXPECT_TRUE(contains(m, name)) << "expected " << name << ", got: " << m;
  };
  prm                         = Parameters();
  prm.material.youngs_modulus = 0.0;
  expect_named(prm, "Material/Young's modulus");
  prm                               = Parameters();
  prm.material.mean_fracture_energy = -5.0;
  expect_named(prm, "Material/Mean fracture energy");
  prm                             = Parameters();
  prm.material.correlation_length = -1.0;
  expect_named(prm, "Material/Correlation length");
  prm                     = Parameters();
  prm.lattice.module_size = 0.0;
  expect_named(prm, "Lattice/Module size");
  prm                 = Parameters();
  prm.specimen.height = 0.0;
  expect_named(prm, "Specimen/Height");
  prm                    = Parameters();
  prm.specimen.thickness = 0.0075;
  expect_named(prm, "Specimen/Thickness");
  prm                           = Parameters();
  prm.loading.displacement_rate = -1.0;
  expect_named(prm, "Loading/Displacement rate");
  prm                           = Parameters();
  prm.loading.displacement_rate = 0.0;
  expect_named(prm, "Loading/Strain rate");
  prm.loading.strain_rate = 1.0;
  EXPECT_EQ(check_error(prm), "");
  prm                            = Parameters();
  prm.loading.final_displacement = -1e-3;
  expect_named(prm, "Loading/Final displacement");
  prm                   = Parameters();
  prm.loading.ramp_time = -1.0;
  expect_named(prm, "Loading/Ramp time");
  prm                  = Parameters();
  prm.grips.held_depth = -0.001;
  expect_named(prm, "Grips/Held depth");
  prm.grips.held_depth = 0.025;
  expect_named(prm, "Grips/Held depth");
  prm.grips.held_depth = 0.0025;
  EXPECT_EQ(check_error(prm), "");
  prm                                = Parameters();
  prm.time_integration.damping_ratio = -0.1;
  expect_named(prm, "Time integration/Damping ratio");
  prm             = Parameters();
  prm.study.sizes = {0.05, 0.055, 0.07, 3.5};
  EXPECT_EQ(check_error(prm), "");
  prm.study.sizes = {0.05, 0.052};
  expect_named(prm, "Study/Sizes");
  prm.study.sizes = {-0.05};
  expect_named(prm, "Study/Sizes");
  prm                    = Parameters();
  prm.study.realizations = 0;
  expect_named(prm, "Study/Realizations");
  prm                  = Parameters();
  prm.output_directory = "";
  expect_named(prm, "Output directory");

  // Coupling: the geometry first, then "not implemented".
  prm                         = Parameters();
  prm.coupling.enabled        = true;
  prm.coupling.lattice_height = 0.06;
  prm.coupling.overlap_width  = 0.01;
  expect_named(prm, "Coupling/Lattice height");
  prm.coupling.lattice_height = 0.02;
  prm.coupling.overlap_width  = -0.01;
  expect_named(prm, "Coupling/Overlap width");
  prm.coupling.overlap_width = 0.02;
  expect_named(prm, "Coupling/Overlap width");
  prm.coupling.overlap_width = 0.01;
  EXPECT_EQ(check_error(prm), "");
  // 0 is automatic, for the band and the overlap alike; negative is not.
  prm.coupling.lattice_height = 0.0;
  prm.coupling.overlap_width  = 0.0;
  EXPECT_EQ(check_error(prm), "");
  prm.coupling.overlap_width = 0.01;
  EXPECT_EQ(check_error(prm), "");
  prm.coupling.lattice_height = -0.01;
  expect_named(prm, "Coupling/Lattice height");
  // A given band with the automatic overlap (2 modules each) must hold two.
  prm.coupling.lattice_height = 0.015;
  prm.coupling.overlap_width  = 0.0;
  expect_named(prm, "Coupling/Lattice height");
  prm.coupling.lattice_height = 0.02;
  EXPECT_EQ(check_error(prm), "");
  prm.coupling.overlap_width = 0.01;
  prm.specimen.shape         = ldemfem::SpecimenParameters::Shape::dogbone;
  prm.specimen.height        = 0.075;
  expect_named(prm, "Coupling/Enabled");
}

// Grips/Type offers the grips of the registry (loading::grip_types()) and no
// other: elastic grips are not declared until they exist (issue 18 item 6).
TEST(Parameters, NotImplementedChoicesAreRejected)
{
  const std::string message = set_error("Grips/Type=elastic");
  EXPECT_TRUE(contains(message,
                       "Grips/Type = elastic does not match the "
                       "pattern [Selection fixed|rotating ]"))
    << message;
  // Rotating grips: for the full lattice and the hybrid (its FE faces).
  EXPECT_EQ(set_error("Grips/Type=rotating"), "");
  Parameters prm;
  prm.grips.type              = "rotating";
  prm.coupling.enabled        = true;
  prm.coupling.lattice_height = 0.02;
  prm.coupling.overlap_width  = 0.01;
  EXPECT_EQ(check_error(prm), "");
}

// Grips/Lateral restraint: true and false as they always were (both faces
// clamped, both frictionless), and lower (the lower face clamped, the upper
// face sliding), refused with rotating grips (a mechanism: the specimen
// turns about the lower hinge), naming the parameter, also in the hybrid,
// which takes all three on its FE faces (fe::FaceSlip).
TEST(Parameters, LateralRestraintChoices)
{
  using Restraint = ldemfem::GripParameters::LateralRestraint;
  // The default: frictionless platens (doc/model.md §2b).
  EXPECT_EQ(Parameters().grips.lateral_restraint, Restraint::none);
  const auto read = [](const std::string &value)
  {
    return ldemfem::read_parameters("", {"Grips/Lateral restraint=" + value})
      .grips.lateral_restraint;
  };
  EXPECT_EQ(read("true"), Restraint::both_faces);
  EXPECT_EQ(read("false"), Restraint::none);
  EXPECT_EQ(read("lower"), Restraint::lower_face);
  const std::string bad = set_error("Grips/Lateral restraint=upper");
  EXPECT_TRUE(contains(bad, "true|false|lower")) << bad;

  EXPECT_EQ(set_error("Grips/Type=rotating"), "");
  const std::string lower_rotating = input_error(
    []
    {
      ldemfem::read_parameters("",
                               {"Grips/Type=rotating",
                                "Grips/Lateral restraint=lower"});
    });
  EXPECT_TRUE(contains(lower_rotating, "Grips/Lateral restraint = lower"))
    << lower_rotating;
  EXPECT_TRUE(contains(lower_rotating, "Grips/Type = fixed")) << lower_rotating;

  Parameters prm;
  prm.coupling.enabled        = true;
  prm.coupling.lattice_height = 0.02;
  prm.coupling.overlap_width  = 0.01;
  EXPECT_EQ(check_error(prm), "");
  prm.grips.lateral_restraint = Restraint::lower_face;
  EXPECT_EQ(check_error(prm), "");
  prm.grips.lateral_restraint = Restraint::none;
  EXPECT_EQ(check_error(prm), "");
  // Rotating grips with the hybrid: clamped or frictionless, not lower.
  prm.grips.type = "rotating";
  EXPECT_EQ(check_error(prm), "");
  prm.grips.lateral_restraint = Restraint::lower_face;
  const std::string rotating  = check_error(prm);
  EXPECT_TRUE(contains(rotating, "Grips/Lateral restraint = lower"))
    << rotating;

  // Written and read back.
  Parameters lower;
  lower.grips.lateral_restraint = Restraint::lower_face;
  std::ostringstream out;
  ldemfem::write_parameters(lower, out);
  EXPECT_TRUE(contains(out.str(), "set Lateral restraint = lower"));
  const TemporaryFile file("lower.prm", out.str());
  expect_equal(ldemfem::read_parameters(file.path, {}), lower);
}

// Loading/Control: constant rate (the default) or quasi-static, with its
// Hold kinetic fraction in (0, 1); quasi-static needs damping (an undamped
// model never settles), each refusal naming the parameter.
TEST(Parameters, LoadingControl)
{
  using Control = ldemfem::LoadingParameters::Control;
  // The default: the quasi-static limit (doc/model.md §2).
  EXPECT_EQ(Parameters().loading.control, Control::quasi_static);
  EXPECT_EQ(Parameters().loading.hold_kinetic_fraction, 1e-3);
  const Parameters qs = ldemfem::read_parameters(
    "", {"Loading/Control=quasi-static", "Loading/Hold kinetic fraction=0.01"});
  EXPECT_EQ(qs.loading.control, Control::quasi_static);
  EXPECT_EQ(qs.loading.hold_kinetic_fraction, 0.01);
  EXPECT_EQ(ldemfem::read_parameters("", {"Loading/Control=constant rate"})
              .loading.control,
            Control::constant_rate);
  const std::string bad = set_error("Loading/Control=slow");
  EXPECT_TRUE(contains(bad, "constant rate|quasi-static")) << bad;
  for (const char *f : {"0", "1", "2"})
  {
    const std::string m
      = set_error(std::string("Loading/Hold kinetic fraction=") + f);
    EXPECT_TRUE(contains(m, "Loading/Hold kinetic fraction")) << m;
    EXPECT_TRUE(contains(m, "outside (0, 1)")) << m;
  }
  const std::string undamped = input_error(
    []
    {
      ldemfem::read_parameters("",
                               {"Loading/Control=quasi-static",
                                "Time integration/Damping ratio=0"});
    });
  EXPECT_TRUE(contains(undamped, "Loading/Control = quasi-static needs"))
    << undamped;
  // Without damping the default control cannot settle: the message says
  // how to run undamped.
  const std::string undamped_default
    = set_error("Time integration/Damping ratio=0");
  EXPECT_TRUE(contains(undamped_default, "Loading/Control = constant rate"))
    << undamped_default;
  EXPECT_NO_THROW(ldemfem::read_parameters(
    "", {"Loading/Control=constant rate", "Time integration/Damping ratio=0"}));

  std::ostringstream out;
  ldemfem::write_parameters(qs, out);
  EXPECT_TRUE(contains(out.str(), "= quasi-static")) << out.str();
  const TemporaryFile file("quasi-static.prm", out.str());
  expect_equal(ldemfem::read_parameters(file.path, {}), qs);
}

namespace
{
  /// The check of @p p fails with a message naming @p name.
  void
  expect_check_names(const Parameters &p, const std::string &name)
  {
    const std::string m = check_error(p);
    EXPECT_TRUE(contains(m, name)) << "expected " << name << ", got: " << m;
  }
} // namespace

// Dog-bones: the default van Vliet shape (neck 0.6 D, r = 0.725 D, height
// 1.5 D) is accepted; impossible notches are refused naming the parameter.
TEST(Parameters, DogBoneGeometryIsChecked)
{
  Parameters prm;
  prm.specimen.shape  = ldemfem::SpecimenParameters::Shape::dogbone;
  prm.specimen.height = 0.075;
  EXPECT_EQ(check_error(prm), "");
  EXPECT_DOUBLE_EQ(prm.specimen.effective_neck_width(), 0.03);
  EXPECT_DOUBLE_EQ(prm.specimen.effective_notch_radius(), 0.03625);
  prm.specimen.height = 0.045; // the notches span 1.0 D: too short
  expect_check_names(prm, "Specimen/Notch radius");
  prm.specimen.height       = 0.075;
  prm.specimen.notch_radius = 0.005; // less than the depth 0.01
  expect_check_names(prm, "Specimen/Notch radius");
  prm.specimen.notch_radius = 0.0;
  prm.specimen.neck_width   = 0.05;
  expect_check_names(prm, "Specimen/Neck width");
}

TEST(Parameters, CorrelationLengthBelowTheGridIsRefused)
{
  Parameters prm;
  prm.material.correlation_length = 0.01;
  EXPECT_EQ(check_error(prm), "");
  prm.material.correlation_length = 0.001;
  expect_check_names(prm, "Material/Correlation length");
}

// The checkpoint's rule (doc/outputs.md, "identity"): a parameters.prm
// that another version wrote, with other documentation and other
// "# default:" comments, gives this version's model_identity() of the
// same values; a changed value of the model changes it, and the output
// entries do not.
TEST(Parameters, ModelIdentityIgnoresDocumentationAndDefaults)
{
  Parameters prm;
  prm.material.density      = 2500.0;
  prm.specimen.width        = 0.1;
  prm.specimen.height       = 0.1;
  prm.output.curve_interval = 7;
  ldemfem::check_parameters(prm);
  std::ostringstream written;
  ldemfem::write_parameters(prm, written);

  // The same values as an older version might have written them: its own
  // wording of the documentation, its own defaults in the comments.
  std::istringstream in(written.str());
  std::string        line, reworded;
  while (std::getline(in, line))
  {
    const auto hash = line.find('#');
    if (hash != std::string::npos)
      line = line.substr(0, hash) + "# an older version's comment";
    reworded += line + "\n# a documentation line of its own\n";
  }
  const std::string identity = ldemfem::model_identity(prm);
  EXPECT_EQ(ldemfem::model_identity(
              ldemfem::read_parameters_text(reworded, "old.prm")),
            identity);
  EXPECT_FALSE(contains(identity, "#"));

  Parameters other       = prm;
  other.output_directory = "else/where";
  other.output.progress_interval += 1;
  EXPECT_EQ(ldemfem::model_identity(other), identity);
  // Without coupling the Coupling entries do nothing (a run of a version
  // whose Far field law defaulted to elastic is the same model); with it
  // they count.
  other.coupling.far_field_law
    = ldemfem::CouplingParameters::FarFieldLaw::elastic;
  other.coupling.lattice_height = 0.05;
  EXPECT_EQ(ldemfem::model_identity(other), identity);
  other.coupling.enabled = true;
  EXPECT_NE(ldemfem::model_identity(other), identity);
  other.coupling         = prm.coupling;
  other.material.density = 2700.0;
  EXPECT_NE(ldemfem::model_identity(other), identity);
  EXPECT_EQ(ldemfem::parameter_difference(identity,
                                          ldemfem::model_identity(other)),
            "Material/Density = 2500 (now 2700)");

  // An unreadable stored text is named as the file it came from.
  EXPECT_TRUE(contains(input_error(
                         []
                         {
                           ldemfem::read_parameters_text(
                             "subsection Material\nset Densty = 1\nend\n",
                             "ck.h5:parameters.prm");
                         }),
                       "ck.h5:parameters.prm:2: unknown parameter"));
}
