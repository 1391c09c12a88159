# SPDX-License-Identifier: BSD-3-Clause
# Consumes the ergohand source tree through add_subdirectory without NLopt (configured with
# -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=TRUE): the core target alone must build and run.
cmake_minimum_required(VERSION 3.21)
project(ergohand_add_subdirectory_core_consumer LANGUAGES CXX)
if(NOT CMAKE_DISABLE_FIND_PACKAGE_NLopt)
  message(FATAL_ERROR "configure this consumer with -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=TRUE")
endif()
add_subdirectory(${ERGOHAND_SOURCE_DIR} ergohand)
if(TARGET ergohand::optimizer)
  message(FATAL_ERROR "ergohand::optimizer must not exist without NLopt")
endif()
add_executable(consumer_core ../consumer_core.cpp)
target_link_libraries(consumer_core PRIVATE ergohand::ergohand)
