# SPDX-License-Identifier: BSD-3-Clause
add_executable(ergohand_quickstart quickstart.cpp)
# ergohand_panda_core (examples/panda): the Panda's kinematics and reachability check.
# The optimiser compiled once (ergohand::optimizer_compiled; docs/performance.md).
target_link_libraries(ergohand_quickstart PRIVATE ergohand::optimizer_compiled
                                                  ergohand_panda_core ergohand_dev_flags)
