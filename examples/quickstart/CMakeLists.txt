# SPDX-License-Identifier: BSD-3-Clause
add_executable(ergohand_quickstart quickstart.cpp)
target_link_libraries(ergohand_quickstart PRIVATE ergohand::optimizer ergohand_dev_flags)
