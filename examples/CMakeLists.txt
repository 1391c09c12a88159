# SPDX-License-Identifier: BSD-3-Clause
add_subdirectory(quickstart)
add_subdirectory(xsens)
add_subdirectory(basics)
add_subdirectory(cli)
