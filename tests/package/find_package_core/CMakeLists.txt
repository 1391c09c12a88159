# SPDX-License-Identifier: BSD-3-Clause
# Consumes an installed ergohand as a user without NLopt would: configured with
# -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=TRUE. The optimizer component must then be reported
# missing, and the core target must configure, build and run.
cmake_minimum_required(VERSION 3.21)
project(ergohand_find_package_core_consumer LANGUAGES CXX)
if(NOT CMAKE_DISABLE_FIND_PACKAGE_NLopt)
  message(FATAL_ERROR "configure this consumer with -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=TRUE")
endif()
find_package(ergohand 0.1 QUIET CONFIG COMPONENTS optimizer)
if(ergohand_FOUND)
  message(FATAL_ERROR "the optimizer component was found although NLopt is unavailable")
endif()
find_package(ergohand 0.1 REQUIRED CONFIG)
if(TARGET ergohand::optimizer)
  message(FATAL_ERROR "ergohand::optimizer must not exist without NLopt")
endif()
add_executable(consumer_core ../consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE ergohand::ergohand)
