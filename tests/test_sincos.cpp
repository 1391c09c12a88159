// SPDX-License-Identifier: BSD-3-Clause
// detail/sincos.hpp: the inline double kernel used by forward kinematics agrees with libm.
#include <ergohand/detail/sincos.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

using ergohand::detail::sincos;

namespace {
/// Error in units of 2^-52 (1 ulp of 1): the kernel's results lie in [−1, 1].
double error_ulp(double got, double want) {
  return std::abs(got - want) / std::numeric_limits<double>::epsilon();
}
}  // namespace

TEST_CASE("double sincos agrees with std::sin and std::cos within 2 ulp of 1", "[sincos]") {
  double worst = 0.0;
  const auto check = [&](double theta) {
    double s = 0, c = 0;
    sincos(theta, s, c);
    worst = std::max({worst, error_ulp(s, std::sin(theta)), error_ulp(c, std::cos(theta))});
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> joint_range(-8.0 * M_PI, 8.0 * M_PI);
  for (int k = 0; k < 200000; ++k) check(joint_range(rng));
  // Quadrant boundaries, where the reduction cancels, and exact special values.
  for (int k = -64; k <= 64; ++k)
    for (const double eps : {0.0, 1e-300, 1e-16, -1e-16, 1e-9, -1e-9}) check(k * M_PI / 4 + eps);
  std::uniform_real_distribution<double> large(-1e6, 1e6);
  for (int k = 0; k < 20000; ++k) check(large(rng));
  INFO("worst error " << worst << " ulp");
  CHECK(worst <= 2.0);

  double s = 1, c = 1;
  sincos(0.0, s, c);
  CHECK(s == 0.0);
  CHECK(c == 1.0);
}

TEST_CASE("sincos falls back to libm beyond 2^20 and for non-finite angles", "[sincos]") {
  double s = 0, c = 0;
  sincos(3e7, s, c);
  CHECK(s == std::sin(3e7));
  CHECK(c == std::cos(3e7));
  sincos(std::numeric_limits<double>::quiet_NaN(), s, c);
  CHECK(std::isnan(s));
  CHECK(std::isnan(c));
  sincos(std::numeric_limits<double>::infinity(), s, c);
  CHECK(std::isnan(s));
  float fs = 0, fc = 0;
  sincos(0.5f, fs, fc);  // other scalar types use std::sin/std::cos
  CHECK(fs == std::sin(0.5f));
  CHECK(fc == std::cos(0.5f));
}

TEST_CASE("the array form gives bit for bit the results of the scalar kernel", "[sincos]") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> joint_range(-8.0 * M_PI, 8.0 * M_PI);
  const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const auto check = [&](const auto& theta) {
    auto s = theta, c = theta;
    ergohand::detail::sincos(theta, s, c);
    for (std::size_t i = 0; i < theta.size(); ++i) {
      double s1 = 0, c1 = 0;
      sincos(theta[i], s1, c1);
      INFO("theta " << theta[i]);
      CHECK(same_bits(s[i], s1));
      CHECK(same_bits(c[i], c1));
    }
  };
  for (int k = 0; k < 2000; ++k) {
    std::array<double, 8> even{};
    std::array<double, 7> odd{};  // the last angle takes the scalar path
    for (double& t : even) t = joint_range(rng);
    for (double& t : odd) t = joint_range(rng);
    check(even);
    check(odd);
  }
  // Every quadrant, signed zeros and the boundaries of the reduction.
  check(std::array<double, 8>{0.0, -0.0, M_PI / 2, -M_PI / 2, M_PI, -M_PI, 3 * M_PI / 4, 1e-300});
  // One angle out of the kernel's range sends the whole array to the libm fallback for it.
  std::array<double, 4> mixed{0.5, 3e7, std::numeric_limits<double>::quiet_NaN(), -1.0};
  check(mixed);
  std::array<double, 4> s{}, c{};
  ergohand::detail::sincos(mixed, s, c);
  CHECK(s[1] == std::sin(3e7));
  CHECK(std::isnan(s[2]));
  CHECK(std::isnan(c[2]));
}
