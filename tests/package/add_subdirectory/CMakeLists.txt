# SPDX-License-Identifier: BSD-3-Clause
# Consumes the ergohand source tree through add_subdirectory.
cmake_minimum_required(VERSION 3.21)
project(ergohand_add_subdirectory_consumer LANGUAGES CXX)
add_subdirectory(${ERGOHAND_SOURCE_DIR} ergohand)
if(ERGOHAND_BUILD_TESTS OR ERGOHAND_INSTALL)
  message(FATAL_ERROR "ergohand's tests and install must default to OFF when not top level")
endif()
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE ergohand::optimizer)
