# SPDX-License-Identifier: BSD-3-Clause
# Consumes an installed ergohand through find_package, with the optimizer component: the
# README example (ergohand::optimizer) and the core-only program (ergohand::ergohand).
cmake_minimum_required(VERSION 3.21)
project(ergohand_find_package_consumer LANGUAGES CXX)
find_package(ergohand 0.1 REQUIRED CONFIG COMPONENTS optimizer)
if(NOT TARGET ergohand::optimizer OR NOT TARGET ergohand::ergohand)
  message(FATAL_ERROR "find_package(ergohand COMPONENTS optimizer) must give both targets")
endif()
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE ergohand::optimizer)
add_executable(consumer_core ../consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE ergohand::ergohand)
enable_testing()
add_test(NAME consumer COMMAND consumer)
add_test(NAME consumer_core COMMAND consumer_core)
