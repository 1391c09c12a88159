# SPDX-License-Identifier: BSD-3-Clause
# The Panda adapter (docs/panda.md): the Panda's kinematics and IK, the Cartesian impedance
# law, the command-stream checks, the move planner and three backends behind one interface
# (dry: kinematic; sim: MuJoCo 2.2.2; franka: libfranka 0.9.2, optional), and the executable
# ergohand_panda. Header-only apart from the backends that link a simulator or libfranka.

# --- Kinematics, IK, controller, checks, motion, dry backend (header-only) -------------------
add_library(ergohand_panda_core INTERFACE)
target_include_directories(ergohand_panda_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ergohand_panda_core INTERFACE ergohand::ergohand)

# --- sim: MuJoCo 2.2.2 (Debian libmujoco-dev + libqhull-dev) ---------------------------------
# (sim section)

# --- franka: libfranka 0.9.2, optional -------------------------------------------------------
# (franka section)

# --- The executable ergohand_panda -----------------------------------------------------------
# (executable section)
