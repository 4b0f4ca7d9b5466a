/**
 * @file
 * The calibration of d_eq on one test (doc/model.md §6c,
 * include/ldemfem/core/calibration.h):
 *  - step 2 (s_LDEM = s, d_eq = s^2 R) against postprocess::brittleness();
 *  - the correction of steps 3-4 (d <- d (sigma/sigma_test)^2 with the
 *    paper's slope) and its bounds;
 *  - the fixed-point iteration on a synthetic peak-stress curve shaped like
 *    Fig. 11 (s / s_LDEM falling with d_eq / L towards a plateau), with a
 *    scatter over seeds: it converges to the d_eq that gives the test's peak;
 *  - the errors for impossible input: a start below the lattice's minimum, a
 *    peak that no allowed d_eq reaches, no convergence;
 *  - the whole calibrate() on a small lattice (6 x 6 x 1 modules of granite,
 *    2 seeds): a "test" simulated at d_eq = 1.465 m with seeds 1-2, the
 *    calibration with seeds 3-4 from the paper's step 2 recovers d_eq within
 *    10 %, writes calibration.json and calibration.csv, and a second call
 *    reuses every run.
 */

#include <ldemfem/core/calibration.h>
#include <ldemfem/core/parameters.h>
#include <ldemfem/core/simulator.h>
#include <ldemfem/postprocess/brittleness.h>

#include <gtest/gtest.h>
#include <mpi.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace
{
  using ldemfem::Calibration;
  using ldemfem::CalibrationOptions;
  using ldemfem::CalibrationTest;
  using ldemfem::InputError;

  /// MPI for the Simulator runs (one process).
  struct MpiSession
  {
    MpiSession()
    {
      int initialised = 0;
      MPI_Initialized(&initialised);
      if (!initialised)
        MPI_Init(nullptr, nullptr);
    }
    ~MpiSession()
    {
      int finalised = 0;
      MPI_Finalized(&finalised);
      if (!finalised)
        MPI_Finalize();
    }
  } mpi_session;

  // The granite of Table 6 on modules of L = 5 mm; R = 0.1 m.
  constexpr double E = 75e9, G_f = 1300.0, L = 0.005, R = 0.1;

  double
  d_min()
  {
    return ldemfem::minimum_characteristic_length(0.25, L);
  }

  /**
   * A synthetic lattice: s / s_LDEM = r(d_eq / L) = 0.6 + 0.8 (L / d_eq)^0.7
   * (falling towards a plateau like Fig. 11), so that the mean peak is
   * sqrt(G_f E / d_eq) / r, and seed k = 0, 1, 2, 3 peaks at that times
   * 1 + 0.01 (k - 1.5) (mean 1).
   */
  double
  synthetic_sigma(const double d_eq)
  {
    const double r = 0.6 + 0.8 * std::pow(L / d_eq, 0.7);
    return std::sqrt(G_f * E / d_eq) / r;
  }

  /// The d_eq where the mean synthetic peak is @p sigma (bisection in ln d).
  double
  synthetic_solution(const double sigma)
  {
    double lo = std::log(d_min()), hi = std::log(100.0);
    for (int i = 0; i < 200; ++i)
    {
      const double mid                                   = 0.5 * (lo + hi);
      (synthetic_sigma(std::exp(mid)) > sigma ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
  }

  Calibration::Sampler
  synthetic_sampler(const unsigned int n_seeds)
  {
    return [n_seeds](const unsigned int, const double d_eq)
    {
      std::vector<double> sigma;
      for (unsigned int k = 0; k < n_seeds; ++k)
        sigma.push_back(synthetic_sigma(d_eq) * (1.0 + 0.01 * (k - 1.5)));
      return sigma;
    };
  }

  CalibrationTest
  granite_test(const double sigma_p)
  {
    return {sigma_p, G_f, E, R, d_min()};
  }

  CalibrationOptions
  options_for(const double sigma_p, const unsigned int seeds = 4)
  {
    CalibrationOptions o;
    o.sigma_p = sigma_p;
    o.seeds   = seeds;
    return o;
  }

  const auto nothing = [](const Calibration &) {};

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

  bool
  contains(const std::string &haystack, const std::string &needle)
  {
    return haystack.find(needle) != std::string::npos;
  }
} // namespace

// Step 2: s_LDEM = s, i.e. d_eq = s^2 R = G_f E / sigma_p^2, with s of
// postprocess::brittleness() (what `ldemfem brittleness` prints); then
// s_LDEM of brittleness() at that d_eq is s to round-off.
TEST(Calibration, StepTwoIsSSquaredR)
{
  for (const double sigma_p : {4.25e6, 13.4e6, 0.059e6})
    for (const double size : {0.012, 0.05, 0.1, 3.5})
    {
      const CalibrationTest                   t{sigma_p, G_f, E, size, d_min()};
      const Calibration                       c(t, options_for(sigma_p));
      const ldemfem::postprocess::Brittleness b
        = ldemfem::postprocess::brittleness(sigma_p, G_f, E, size);
      EXPECT_EQ(c.test_s(), b.s);
      EXPECT_DOUBLE_EQ(c.step_two_d_eq(), b.s * b.s * size);
      EXPECT_DOUBLE_EQ(c.step_two_d_eq(), G_f * E / (sigma_p * sigma_p));
      const ldemfem::postprocess::Brittleness at_step_two
        = ldemfem::postprocess::brittleness(
          sigma_p, G_f, E, size, c.step_two_d_eq());
      EXPECT_NEAR(at_step_two.s_ldem, b.s, 1e-14 * b.s);
    }
}

// Steps 3-4 with the paper's slope -1/2: d <- d (sigma / sigma_test)^2, as
// d <- R (s_test s_LDEM / s)^2; the factor within [1/4, 4], never below the
// minimum, rounded to 6 digits.
TEST(Calibration, CorrectionIsThePapersStepThree)
{
  const double d = 0.534, sigma = 20e6, sigma_test = 13.4e6;
  const double next
    = Calibration::corrected_d_eq(d, sigma, sigma_test, -0.5, d_min());
  EXPECT_NEAR(next, d * std::pow(sigma / sigma_test, 2), 1e-5 * next);
  // The same as the paper's step 3 with the simulated s / s_LDEM.
  const double K_c    = std::sqrt(G_f * E);
  const double s_test = K_c / (sigma_test * std::sqrt(R));
  const double s_sim = K_c / (sigma * std::sqrt(R)), s_ldem = std::sqrt(d / R);
  const double paper = R * std::pow(s_test * s_ldem / s_sim, 2);
  EXPECT_NEAR(next, paper, 1e-5 * paper);
  EXPECT_EQ(Calibration::corrected_d_eq(1.0, 100e6, 1e6, -0.5, d_min()), 4.0);
  EXPECT_EQ(Calibration::corrected_d_eq(1.0, 1e6, 100e6, -0.5, d_min()), 0.25);
  EXPECT_EQ(Calibration::corrected_d_eq(0.01, 1e6, 100e6, -0.5, d_min()),
            d_min());
  EXPECT_THROW(Calibration::corrected_d_eq(1.0, 1e6, 2e6, 0.1, d_min()),
               std::invalid_argument);
}

// The fixed point on the synthetic lattice, from the paper's step 2: within
// the tolerance in a few iterations, at the d_eq that gives the test's mean
// peak (to the tolerance), and with the seeds' d_eq scattered as their peaks.
TEST(Calibration, ConvergesOnASyntheticLattice)
{
  for (const double d_true : {0.02, 0.15, 1.465})
  {
    const double sigma_test = synthetic_sigma(d_true);
    Calibration  c(granite_test(sigma_test), options_for(sigma_test));
    unsigned int calls = 0;
    c.run(synthetic_sampler(4), [&](const Calibration &) { ++calls; });
    ASSERT_TRUE(c.converged()) << "d_true " << d_true;
    EXPECT_EQ(calls, c.iterations().size());
    EXPECT_LE(c.iterations().size(), 5u) << "d_true " << d_true;
    const double d_solution = synthetic_solution(sigma_test);
    EXPECT_NEAR(d_solution, d_true, 1e-9 * d_true);
    // 1 % in sigma is 1 % / |p| in d_eq: 2 % for the paper's slope -1/2,
    // 4 % where the synthetic curve's slope is -1/4 (small d_eq / L).
    EXPECT_NEAR(c.d_eq(), d_true, 0.04 * d_true) << "d_true " << d_true;
    EXPECT_LE(std::abs(c.iterations().back().miss), 0.01);
    EXPECT_EQ(c.iterations().front().d_eq, c.first_d_eq());
    for (std::size_t i = 1; i < c.iterations().size(); ++i)
    {
      const double ratio = c.iterations()[i].d_eq / c.iterations()[i - 1].d_eq;
      EXPECT_LE(ratio, 4.0 * (1 + 1e-6));
      EXPECT_GE(ratio, 0.25 * (1 - 1e-6));
      EXPECT_EQ(c.iterations()[i].d_eq, c.iterations()[i - 1].next_d_eq);
    }
    EXPECT_EQ(c.iterations().front().slope, -0.5);
    // Seeds 1 % apart in sigma: their d_eq about 2 % apart.
    const std::vector<double> per_seed = c.d_eq_per_seed();
    ASSERT_EQ(per_seed.size(), 4u);
    EXPECT_GT(per_seed[3], per_seed[0]);
    EXPECT_GT(c.d_eq_standard_error(), 0.0);
    EXPECT_LT(c.d_eq_standard_error(), 0.04 * c.d_eq());
    EXPECT_NEAR(c.d_eq_standard_error(),
                c.d_eq_seed_sd() / 2.0,
                1e-12 * c.d_eq_seed_sd());
  }
}

// The errors: one line each, as InputError.
TEST(Calibration, ImpossibleInput)
{
  // A start below 22/15 L.
  CalibrationOptions o = options_for(13.4e6);
  o.start              = 0.5 * d_min();
  const std::string start_error
    = input_error([&] { Calibration(granite_test(13.4e6), o); });
  EXPECT_TRUE(contains(start_error, "--d-eq-start"));
  EXPECT_TRUE(contains(start_error, "below the lattice's minimum"));
  EXPECT_TRUE(contains(start_error, "22/15 L"));
  EXPECT_EQ(start_error.find('\n'), std::string::npos);

  // A peak above what the lattice gives at its minimum d_eq: the first
  // iteration runs at the minimum (step 2 is far below it) and stops there.
  const double too_strong = 2.0 * synthetic_sigma(d_min());
  Calibration  c(granite_test(too_strong), options_for(too_strong));
  EXPECT_EQ(c.first_d_eq(), d_min());
  const std::string reach_error
    = input_error([&] { c.run(synthetic_sampler(4), nothing); });
  EXPECT_TRUE(contains(reach_error, "reached by no d_eq"));
  EXPECT_TRUE(contains(reach_error, "minimum d_eq"));
  EXPECT_EQ(reach_error.find('\n'), std::string::npos);
  EXPECT_EQ(c.iterations().size(), 1u);
  EXPECT_FALSE(c.converged());

  // Reached at the minimum itself: converges there or above.
  const double just = synthetic_sigma(d_min());
  Calibration  at_minimum(granite_test(just), options_for(just));
  at_minimum.run(synthetic_sampler(4), nothing);
  EXPECT_TRUE(at_minimum.converged());
  EXPECT_NEAR(at_minimum.d_eq(), d_min(), 0.04 * d_min());

  // Bad options.
  CalibrationOptions bad = options_for(13.4e6);
  bad.tolerance          = 0.0;
  EXPECT_TRUE(
    contains(input_error([&] { Calibration(granite_test(13.4e6), bad); }),
             "--tolerance"));
  bad       = options_for(13.4e6);
  bad.seeds = 0;
  EXPECT_TRUE(
    contains(input_error([&] { Calibration(granite_test(13.4e6), bad); }),
             "--seeds"));

  // No convergence in one iteration from far away: a runtime error, with
  // the iteration kept.
  CalibrationOptions once = options_for(synthetic_sigma(1.0));
  once.max_iterations     = 1;
  Calibration slow(granite_test(once.sigma_p), once);
  EXPECT_THROW(slow.run(synthetic_sampler(4), nothing), std::runtime_error);
  EXPECT_EQ(slow.iterations().size(), 1u);
}

// The whole calibrate() on 6 x 6 x 1 modules of granite: seeds 1-2 at
// d_eq = 1.465 m are the test; seeds 3-4 recover d_eq from the paper's step
// 2 within 10 %; a second call runs nothing new.
TEST(Calibration, RecoversTheDeqOfASimulatedTest)
{
  namespace fs = std::filesystem;
  const std::string root
    = (fs::temp_directory_path()
       / ("ldemfem_calibration_test_" + std::to_string(::getpid())))
        .string();
  fs::remove_all(root);
  ldemfem::Parameters prm
    = ldemfem::read_parameters("",
                               {"Specimen/Width=0.03",
                                "Specimen/Height=0.03",
                                "Output/Plots=false",
                                "Output/Field interval=1",
                                "Output/Checkpoint wall interval=0"});
  ldemfem::RunOptions quiet;
  quiet.quiet = true;

  double sigma_test = 0.0;
  for (const unsigned int seed : {1u, 2u})
  {
    ldemfem::Parameters p = prm;
    p.random_seed         = seed;
    p.output_directory    = root + "/test/seed" + std::to_string(seed);
    ldemfem::Simulator(p, quiet).run();
    std::ifstream  in(p.output_directory + "/summary.json");
    nlohmann::json j;
    in >> j;
    sigma_test += 0.5 * j["results"]["sigma_p"].get<double>();
  }

  prm.random_seed      = 3;
  prm.output_directory = root + "/calibration";
  CalibrationOptions o;
  o.sigma_p = sigma_test;
  o.seeds   = 2;
  ldemfem::calibrate(prm, o, quiet);

  std::ifstream  in(prm.output_directory + "/calibration.json");
  nlohmann::json j;
  in >> j;
  ASSERT_TRUE(j["converged"].get<bool>());
  const double d_eq = j["d_eq"].get<double>();
  EXPECT_NEAR(d_eq, 1.465, 0.10 * 1.465);
  EXPECT_LE(j["iterations"].size(), 6u);
  EXPECT_NEAR(j["iterations"][0]["d_eq"].get<double>(),
              G_f * E / (sigma_test * sigma_test),
              1e-5 * G_f * E / (sigma_test * sigma_test));
  EXPECT_LE(std::abs(j["iterations"].back()["miss"].get<double>()), 0.01);
  EXPECT_TRUE(j["d_eq_standard_error"].is_number());
  EXPECT_EQ(j["procedure"]["seeds"], nlohmann::json({3, 4}));
  const std::size_t n = j["iterations"].size();
  for (std::size_t i = 1; i <= n; ++i)
    for (const unsigned int seed : {3u, 4u})
      EXPECT_TRUE(fs::exists(prm.output_directory + "/iteration"
                             + std::to_string(i) + "/seed"
                             + std::to_string(seed) + "/summary.json"));
  std::ifstream csv(prm.output_directory + "/calibration.csv");
  std::string   line;
  std::size_t   rows = 0;
  while (std::getline(csv, line))
    ++rows;
  EXPECT_EQ(rows, n + 1);

  // Again: every run is reused (same files, same result).
  const auto time_of = [&](const std::size_t i)
  {
    return fs::last_write_time(prm.output_directory + "/iteration"
                               + std::to_string(i) + "/seed3/summary.json");
  };
  const auto before = time_of(n);
  ldemfem::calibrate(prm, o, quiet);
  EXPECT_EQ(time_of(n), before);
  std::ifstream  again(prm.output_directory + "/calibration.json");
  nlohmann::json k;
  again >> k;
  EXPECT_EQ(k["d_eq"], j["d_eq"]);

  // Another test into the same directory is refused before running.
  CalibrationOptions other = o;
  other.sigma_p            = 1.1 * sigma_test;
  EXPECT_TRUE(
    contains(input_error([&] { ldemfem::calibrate(prm, other, quiet); }),
             "holds a calibration for another test"));
  fs::remove_all(root);
}
