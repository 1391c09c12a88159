# SPDX-License-Identifier: BSD-3-Clause
# The example programs (the quickstart and the single-feature basics) are thin users of the
# library; the sanitizer suite leaves them out (they are built and run in the Release suite).
option(ERGOHAND_BUILD_EXAMPLE_PROGRAMS "Build the quickstart and examples/basics" ON)
if(ERGOHAND_BUILD_EXAMPLE_PROGRAMS)
  add_subdirectory(quickstart)
  add_subdirectory(basics)
endif()
add_subdirectory(xsens)
add_subdirectory(cli)
add_subdirectory(panda)
