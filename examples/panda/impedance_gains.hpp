// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The gains of the Panda adapter's Cartesian impedance law (controller.hpp; docs/panda.md §4)
/// and their check: what a request or a backend's options hold, without the law itself.
#pragma once

#include <ergohand/types.hpp>

#include <cmath>
#include <string>
#include <utility>

namespace ergohand::panda {

/// Gains of the impedance law. Defaults for handing an object to a person: 1000 N/m and
/// 50 Nm/rad make the TCP yield about 1 cm to a 10 N pull of the taker (a compliant, not a
/// rigid hand), a third of libfranka's internal default of 3000 N/m and 300 Nm/rad
/// (examples_common.cpp), and stiff enough that the feed-forward tracking of a comfort-limited
/// move stays within millimetres. Damping 2·√K (libfranka's example rule, critical for a unit
/// mass). Null space: 10 Nm/rad toward the reference posture, 2·√10 Nm·s/rad.
/// Whenever the mass matrix M is given, `damping_ratio` ζ > 0 (default 1: critical) replaces
/// the two task-space dampings by the double diagonalisation of Albu-Schäffer et al. (ICRA
/// 2003): with the generalised eigenproblem K·v = ω²·Λ·v (Vᵀ·Λ·V = I), D = Λ·V·diag(2ζω)·Vᵀ·Λ,
/// critical for the arm's own Cartesian inertia Λ (tens of kg along a stretched arm, where
/// 2·√K leaves a slow oscillation with ζ ≈ 0.3). The two dampings apply without M or with ζ = 0.
struct ImpedanceGains {
  double translational_stiffness{1000.0};            ///< [N/m], every axis of R
  double rotational_stiffness{50.0};                 ///< [Nm/rad]
  double translational_damping{63.245553203367585};  ///< [N·s/m] (2·√1000)
  double rotational_damping{14.142135623730951};     ///< [Nm·s/rad] (2·√50)
  double nullspace_stiffness{10.0};                  ///< [Nm/rad]
  double nullspace_damping{6.324555320336759};       ///< [Nm·s/rad] (2·√10)
  double regularisation{1e-6};  ///< λ in (J·Jᵀ + λ·I)⁻¹ and in Λ's inverse [m², 1/kg]
  double damping_ratio{1.0};    ///< ζ of every task-space mode with M; 0: the dampings above

  /// libfranka's example: 150 N/m, 10 Nm/rad, damping 2·√K (ζ = 0), no null-space term.
  [[nodiscard]] static ImpedanceGains libfranka_example() {
    ImpedanceGains g;
    g.translational_stiffness = 150.0;
    g.rotational_stiffness = 10.0;
    g.translational_damping = 2.0 * std::sqrt(150.0);
    g.rotational_damping = 2.0 * std::sqrt(10.0);
    g.nullspace_stiffness = 0.0;
    g.nullspace_damping = 0.0;
    g.damping_ratio = 0.0;
    return g;
  }
};

/// Throws Error("gains.<field>", …) unless every gain is finite and ≥ 0 (λ > 0). Setup time.
inline void validate(const ImpedanceGains& g) {
  const std::pair<const char*, double> fields[] = {
      {"translational_stiffness", g.translational_stiffness},
      {"rotational_stiffness", g.rotational_stiffness},
      {"translational_damping", g.translational_damping},
      {"rotational_damping", g.rotational_damping},
      {"nullspace_stiffness", g.nullspace_stiffness},
      {"nullspace_damping", g.nullspace_damping},
      {"damping_ratio", g.damping_ratio}};
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v) || v < 0.0)
      throw Error(std::string("gains.") + name,
                  "must be a finite number >= 0, got " + std::to_string(v));
  if (!std::isfinite(g.regularisation) || !(g.regularisation > 0.0))
    throw Error("gains.regularisation",
                "must be a finite number > 0, got " + std::to_string(g.regularisation));
}

}  // namespace ergohand::panda
