// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Everything ergohand offers except the optimiser: kinematics, costs, the problem and its
/// evaluation, the solution types, trajectories, filters and metrics. Eigen only: link
/// ergohand::ergohand. For HandoverOptimizer include optimizer.hpp (or ergohand.hpp) and link
/// ergohand::optimizer, which adds NLopt.
#pragma once

#include <ergohand/anthropometry.hpp>
#include <ergohand/arm_model.hpp>
#include <ergohand/bspline.hpp>
#include <ergohand/costs.hpp>
#include <ergohand/dh_chain.hpp>
#include <ergohand/filters.hpp>
#include <ergohand/handover_target.hpp>
#include <ergohand/impairment.hpp>
#include <ergohand/metrics.hpp>
#include <ergohand/motion_metrics.hpp>
#include <ergohand/posture_fit.hpp>
#include <ergohand/problem.hpp>
#include <ergohand/range_of_motion.hpp>
#include <ergohand/smoothness.hpp>
#include <ergohand/solution.hpp>
#include <ergohand/task.hpp>
#include <ergohand/trajectory.hpp>
#include <ergohand/types.hpp>
#include <ergohand/version.hpp>
