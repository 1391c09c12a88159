# SPDX-License-Identifier: BSD-3-Clause
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 2 REQUIRED CONFIG)  # Debian libcli11-dev, header-only
add_executable(ergohand_cli main.cpp report/report.cpp)
set_target_properties(ergohand_cli PROPERTIES OUTPUT_NAME ergohand)
# Unlike ergohand_panda, left at -O0 in Debug (docs/performance.md, "CI build time").
target_link_libraries(ergohand_cli PRIVATE ergohand::optimizer_compiled
                                           nlohmann_json::nlohmann_json CLI11::CLI11
                                           ergohand_xsens ergohand_dev_flags ergohand::stats_compiled)
