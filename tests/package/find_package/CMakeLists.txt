# SPDX-License-Identifier: BSD-3-Clause
# Consumes an installed ergohand through find_package, with the optimizer component: the
# README example (ergohand::optimizer), the core-only program (ergohand::ergohand) and, with
# the stats component, a program of the study's statistics (ergohand::stats).
cmake_minimum_required(VERSION 3.21)
project(ergohand_find_package_consumer LANGUAGES CXX)
find_package(ergohand 0.1 REQUIRED CONFIG COMPONENTS optimizer stats)
if(NOT TARGET ergohand::optimizer OR NOT TARGET ergohand::ergohand OR NOT TARGET ergohand::stats)
  message(FATAL_ERROR "find_package(ergohand COMPONENTS optimizer stats) must give three targets")
endif()
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE ergohand::optimizer)
add_executable(consumer_core ../consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE ergohand::ergohand)
add_executable(consumer_stats ../consumer_stats.cpp)
target_link_libraries(consumer_stats PRIVATE ergohand::stats)
enable_testing()
add_test(NAME consumer COMMAND consumer)
add_test(NAME consumer_core COMMAND consumer_core)
add_test(NAME consumer_stats COMMAND consumer_stats)
