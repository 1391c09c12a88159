// SPDX-License-Identifier: BSD-3-Clause
// smoothness.hpp: SPARC, DLJ and LDLJ against the reference code's doctest values
// (siva82kb/SPARC, Balasubramanian et al. 2015) and the minimum-jerk values of
// docs/metrics.md §7, their invariances, the FFT against a direct DFT, and
// the validation messages.
#include <ergohand/smoothness.hpp>
#include "helpers/errors.hpp"
#include "helpers/motion_samples.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <random>

using namespace ergohand;
using ergohand::test::error_of;

namespace {

/// exp(−5 t²), t ∈ [−1, 1) in steps of 0.01 (200 samples at 100 Hz).
template <typename Scalar>
SampleVector<Scalar> gaussian_speed() {
  SampleVector<Scalar> v(200);
  for (Eigen::Index k = 0; k < 200; ++k) {
    const double t = -1.0 + 0.01 * double(k);
    v(k) = Scalar(std::exp(-5.0 * t * t));
  }
  return v;
}

/// Minimum-jerk speed profile of duration 1 s, sampled at fs (t = 0..1 inclusive).
SampleVector<double> min_jerk_speed(double fs) {
  const Eigen::Index n = static_cast<Eigen::Index>(std::llround(fs)) + 1;
  SampleVector<double> v(n);
  for (Eigen::Index k = 0; k < n; ++k) v(k) = test::min_jerk_ds(double(k) / fs);
  return v;
}

}  // namespace

TEST_CASE("SPARC and LDLJ of the reference Gaussian speed profile", "[smoothness]") {
  const SampleVector<double> v = gaussian_speed<double>();
  CHECK(sparc<double>(v, 100.0) == Approx(-1.41403).margin(1e-4));
  CHECK(dimensionless_jerk<double>(v, 100.0) == Approx(-335.74684).epsilon(1e-6));
  CHECK(log_dimensionless_jerk<double>(v, 100.0) == Approx(-5.81636).margin(1e-4));
  CHECK(sparc_fft_size(200, 4) == 4096);  // 2^(⌈log₂ 200⌉ + 4)
  CHECK(sparc_fft_size(256, 4) == 4096);
  CHECK(sparc_fft_size(257, 0) == 512);
}

TEST_CASE("SPARC and LDLJ in single precision", "[smoothness]") {
  const SampleVector<float> v = gaussian_speed<float>();
  CHECK(sparc<float>(v, 100.0f) == Approx(-1.41403).margin(2e-3));
  CHECK(log_dimensionless_jerk<float>(v, 100.0f) == Approx(-5.81636).margin(2e-3));
}

TEST_CASE("SPARC and LDLJ of a minimum-jerk speed profile (docs/metrics.md §7)", "[smoothness]") {
  CHECK(sparc<double>(min_jerk_speed(100.0), 100.0) == Approx(-1.406).margin(1e-3));
  CHECK(sparc<double>(min_jerk_speed(1000.0), 1000.0) == Approx(-1.402).margin(1e-3));
  CHECK(log_dimensionless_jerk<double>(min_jerk_speed(100.0), 100.0) ==
        Approx(-5.302).margin(2e-3));
  CHECK(log_dimensionless_jerk<double>(min_jerk_speed(1000.0), 1000.0) ==
        Approx(-5.320).margin(2e-3));
  // Continuous limit: −ln(720 / 1.875²) = −5.322.
  CHECK(-std::log(720.0 / (1.875 * 1.875)) == Approx(-5.322).margin(1e-3));
}

TEST_CASE("SPARC and LDLJ are amplitude-free and penalise extra submovements", "[smoothness]") {
  const SampleVector<double> v = min_jerk_speed(100.0);
  const SampleVector<double> scaled = 7.5 * v;
  CHECK(sparc<double>(scaled, 100.0) == Approx(sparc<double>(v, 100.0)).epsilon(1e-12));
  CHECK(log_dimensionless_jerk<double>(scaled, 100.0) ==
        Approx(log_dimensionless_jerk<double>(v, 100.0)).epsilon(1e-12));
  // Two overlapping submovements: less smooth by both measures.
  SampleVector<double> two(151);
  for (Eigen::Index k = 0; k < 151; ++k) {
    const double t = double(k) / 100.0;
    two(k) = (t <= 1.0 ? test::min_jerk_ds(t) : 0.0) +
             (t >= 0.5 ? 0.8 * test::min_jerk_ds(std::min(1.0, t - 0.5)) : 0.0);
  }
  CHECK(sparc<double>(two, 100.0) < sparc<double>(v, 100.0) - 0.1);
  CHECK(log_dimensionless_jerk<double>(two, 100.0) < log_dimensionless_jerk<double>(v, 100.0));
  // A lower cut-off keeps fewer bins: never a longer arc than the default.
  SparcOptions<double> narrow;
  narrow.max_cutoff_hz = 2.0;
  CHECK(sparc<double>(two, 100.0, narrow) >= sparc<double>(two, 100.0));
}

TEST_CASE("the radix-2 FFT matches a direct DFT", "[smoothness]") {
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  for (std::size_t n : {1u, 2u, 8u, 64u, 512u}) {
    std::vector<std::complex<double>> x(n), X(n);
    for (auto& v : x) v = {g(rng), g(rng)};
    X = x;
    detail::fft_in_place(X.data(), n);
    double worst = 0;
    for (std::size_t k = 0; k < n; ++k) {
      std::complex<double> s = 0;
      for (std::size_t j = 0; j < n; ++j)
        s += x[j] * std::polar(1.0, -2 * kPi<double> * double(j * k % n) / double(n));
      worst = std::max(worst, std::abs(s - X[k]));
    }
    INFO("n " << n);
    CHECK(worst < 1e-10 * double(n + 1));
  }
  CHECK(detail::is_power_of_two(1024));
  CHECK_FALSE(detail::is_power_of_two(1000));
  CHECK(detail::next_power_of_two(1000) == 1024);
}

TEST_CASE("SPARC input and options are validated with the field named", "[smoothness]") {
  const SampleVector<double> v = gaussian_speed<double>();
  auto e = error_of([&] { (void)sparc<double>(v.head(1), 100.0); });
  REQUIRE(e);
  CHECK(e->field() == "speed");
  CHECK_THAT(e->reason(), Catch::Contains("at least 2"));
  SampleVector<double> bad = v;
  bad(3) = std::nan("");
  e = error_of([&] { (void)sparc<double>(bad, 100.0); });
  REQUIRE(e);
  CHECK(e->field() == "speed");
  e = error_of([&] { (void)sparc<double>(v, 0.0); });
  REQUIRE(e);
  CHECK(e->field() == "sample_rate_hz");
  SparcOptions<double> o;
  o.amplitude_threshold = 1.5;
  CHECK(validate(o).field == "amplitude_threshold");
  o = {};
  o.padding_level = 9;
  CHECK(validate(o).field == "padding_level");
  o = {};
  o.max_cutoff_hz = -1;
  CHECK(validate(o).field == "max_cutoff_hz");
  // No movement: NaN rather than a number.
  const SampleVector<double> zero = SampleVector<double>::Zero(50);
  CHECK(std::isnan(sparc<double>(zero, 100.0)));
  CHECK(std::isnan(log_dimensionless_jerk<double>(zero, 100.0)));
}
