# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.21...3.28)

# The version lives in include/ergohand/version.hpp only.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/ergohand/version.hpp ergohand_version_lines
     REGEX "#define ERGOHAND_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(part MAJOR MINOR PATCH)
  string(REGEX MATCH "ERGOHAND_VERSION_${part} ([0-9]+)" _ "${ergohand_version_lines}")
  set(ergohand_version_${part} ${CMAKE_MATCH_1})
endforeach()

project(
  ergohand
  VERSION ${ergohand_version_MAJOR}.${ergohand_version_MINOR}.${ergohand_version_PATCH}
  DESCRIPTION "Handover postures that spare prosthesis users compensatory movements"
  LANGUAGES CXX)

option(ERGOHAND_BUILD_TESTS "Build the Catch2 test suite" ${PROJECT_IS_TOP_LEVEL})
option(ERGOHAND_BUILD_EXAMPLES "Build the quickstart and the ergohand CLI" ${PROJECT_IS_TOP_LEVEL})
option(ERGOHAND_BUILD_BENCHMARKS "Build the Google Benchmark suite" OFF)
option(ERGOHAND_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(ERGOHAND_WERROR "Treat warnings as errors in tests, examples and benchmarks"
       ${PROJECT_IS_TOP_LEVEL})
set(ERGOHAND_SANITIZE
    ""
    CACHE STRING "Sanitizers for tests and examples, e.g. address,undefined")

include(GNUInstallDirs)

# Two targets: ergohand::ergohand (Eigen only: kinematics, costs, the problem, trajectories,
# metrics, the solution types) and ergohand::optimizer (adds NLopt, for optimizer.hpp and the
# umbrella ergohand.hpp). NLopt is required only to build this project's own tests, examples
# and benchmarks; a consumer through add_subdirectory without NLopt gets the core target.
# Debian 12: Eigen's config has no usable version check; NLopt may be found through the C or
# the C++ config, exporting NLopt::nlopt or NLopt::nlopt_cxx. We use its C API either way.
find_package(Eigen3 REQUIRED NO_MODULE)
if(ERGOHAND_BUILD_TESTS OR ERGOHAND_BUILD_EXAMPLES OR ERGOHAND_BUILD_BENCHMARKS)
  find_package(NLopt REQUIRED CONFIG)
else()
  find_package(NLopt CONFIG QUIET)
endif()
if(TARGET NLopt::nlopt)
  set(ERGOHAND_NLOPT_TARGET NLopt::nlopt)
elseif(TARGET NLopt::nlopt_cxx)
  set(ERGOHAND_NLOPT_TARGET NLopt::nlopt_cxx)
elseif(NLopt_FOUND)
  message(FATAL_ERROR "NLopt was found but exports neither NLopt::nlopt nor NLopt::nlopt_cxx")
else()
  message(STATUS "ergohand: NLopt not found; only ergohand::ergohand (no optimizer) is available")
endif()

add_library(ergohand INTERFACE)
add_library(ergohand::ergohand ALIAS ergohand)
target_compile_features(ergohand INTERFACE cxx_std_17)
target_include_directories(
  ergohand INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ergohand INTERFACE Eigen3::Eigen)

if(ERGOHAND_NLOPT_TARGET)
  add_library(ergohand_optimizer INTERFACE)
  add_library(ergohand::optimizer ALIAS ergohand_optimizer)
  set_target_properties(ergohand_optimizer PROPERTIES EXPORT_NAME optimizer)
  # Consumers may find either NLopt config too, so the installed target picks whichever exists.
  target_link_libraries(
    ergohand_optimizer
    INTERFACE
      ergohand $<BUILD_INTERFACE:${ERGOHAND_NLOPT_TARGET}>
      $<INSTALL_INTERFACE:$<IF:$<TARGET_EXISTS:NLopt::nlopt>,NLopt::nlopt,NLopt::nlopt_cxx>>)
endif()

# ergohand::stats (include/ergohand/stats/, docs/stats.md): the study's statistics, which take
# their distributions from Boost.Math (header-only, Debian libboost-math-dev). The core
# targets stay free of Boost; this one exists only when Boost is found.
if(ERGOHAND_BUILD_TESTS OR ERGOHAND_BUILD_EXAMPLES)
  find_package(Boost 1.74 REQUIRED)
else()
  find_package(Boost 1.74 QUIET)
endif()
if(TARGET Boost::headers)
  add_library(ergohand_stats INTERFACE)
  add_library(ergohand::stats ALIAS ergohand_stats)
  set_target_properties(ergohand_stats PROPERTIES EXPORT_NAME stats)
  target_link_libraries(ergohand_stats INTERFACE ergohand Boost::headers)
endif()

# Warnings and sanitizers for our own binaries only, never for consumers of the target:
# ergohand_dev_flags with ERGOHAND_SANITIZE, and ergohand_threads_dev_flags for the
# multi-threaded program ergohand_panda, with ERGOHAND_SANITIZE_THREADS when that is set (for
# example "thread": ThreadSanitizer cannot share a process with AddressSanitizer, and
# ergohand_panda is its own process; docs/online.md §5).
set(ERGOHAND_SANITIZE_THREADS
    ""
    CACHE STRING "Sanitizers for ergohand_panda instead of ERGOHAND_SANITIZE, e.g. thread")
function(ergohand_add_dev_flags name sanitizers)
  add_library(${name} INTERFACE)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                             -Wnon-virtual-dtor -Wcast-align)
    if(ERGOHAND_WERROR)
      target_compile_options(${name} INTERFACE -Werror)
    endif()
    if(sanitizers)
      target_compile_options(${name} INTERFACE -fsanitize=${sanitizers} -fno-omit-frame-pointer
                                               -fno-sanitize-recover=all)
      target_link_options(${name} INTERFACE -fsanitize=${sanitizers})
      target_compile_definitions(${name} INTERFACE ERGOHAND_SANITIZED)
    endif()
  endif()
endfunction()
ergohand_add_dev_flags(ergohand_dev_flags "${ERGOHAND_SANITIZE}")
if(ERGOHAND_SANITIZE_THREADS)
  ergohand_add_dev_flags(ergohand_threads_dev_flags "${ERGOHAND_SANITIZE_THREADS}")
else()
  add_library(ergohand_threads_dev_flags ALIAS ergohand_dev_flags)
endif()

# Separate compilation (docs/performance.md, "Separate compilation"): a target that links
# ergohand::compiled sees ERGOHAND_SEPARATE_COMPILATION, under which fit_posture<double> and
# compute_motion_metrics<double> are instantiated once (src/posture_fit.cpp,
# src/motion_metrics.cpp); one that links ergohand::optimizer_compiled also sees only the
# declarations of HandoverOptimizer's members, compiled in src/optimizer.cpp; one that links
# ergohand::stats_compiled, those of the statistics' distributions and eigenvalues, compiled
# with Boost.Math in src/stats.cpp. The project's tests and programs use them (5-12 CPU-s
# less per unit that solves, fits, scores or tests; the benchmarks stay header-only);
# add_subdirectory users may. Not installed: the package stays header-only. -O1 in Debug, as
# the real-time paths that use them are (examples/panda). The first two have a _threads
# variant with ergohand_panda's sanitizers (ERGOHAND_SANITIZE_THREADS).
function(ergohand_compiled_library name flags public)
  # Built only for the targets that link it: an add_subdirectory user who does not, pays nothing.
  add_library(${name} STATIC EXCLUDE_FROM_ALL ${ARGN})
  target_link_libraries(${name} PUBLIC ${public} PRIVATE ${flags})
  target_compile_definitions(${name} PUBLIC ERGOHAND_SEPARATE_COMPILATION)
  target_compile_options(${name} PRIVATE $<$<CONFIG:Debug>:-O1>)
endfunction()
# The sets of sanitizers a library is built for (examples/panda uses them too):
# ergohand_dev_flags, for the tests, and ergohand_threads_dev_flags when
# ERGOHAND_SANITIZE_THREADS gives ergohand_panda other sanitizers. ergohand_library_suffix
# names the variant: <name> for the first, <name>_threads for the second.
set(ergohand_library_variants ergohand_dev_flags)
if(ERGOHAND_SANITIZE_THREADS)
  list(APPEND ergohand_library_variants ergohand_threads_dev_flags)
endif()
function(ergohand_library_suffix flags out)
  if(flags STREQUAL "ergohand_threads_dev_flags")
    set(${out} _threads PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()
foreach(flags IN LISTS ergohand_library_variants)
  ergohand_library_suffix(${flags} suffix)
  ergohand_compiled_library(ergohand_compiled${suffix} ${flags} ergohand src/posture_fit.cpp
                            src/motion_metrics.cpp)
  if(TARGET ergohand_optimizer)
    ergohand_compiled_library(ergohand_optimizer_compiled${suffix} ${flags}
                              "ergohand_optimizer;ergohand_compiled${suffix}" src/optimizer.cpp)
  endif()
endforeach()
unset(suffix)
unset(flags)
add_library(ergohand::compiled ALIAS ergohand_compiled)
if(TARGET ergohand_stats)
  ergohand_compiled_library(ergohand_stats_compiled ergohand_dev_flags
                            "ergohand_stats;ergohand_compiled" src/stats.cpp)
  add_library(ergohand::stats_compiled ALIAS ergohand_stats_compiled)
endif()
if(TARGET ergohand_optimizer)
  add_library(ergohand::optimizer_compiled ALIAS ergohand_optimizer_compiled)
endif()
if(NOT ERGOHAND_SANITIZE_THREADS)
  add_library(ergohand_compiled_threads ALIAS ergohand_compiled)
  if(TARGET ergohand_optimizer)
    add_library(ergohand_optimizer_compiled_threads ALIAS ergohand_optimizer_compiled)
  endif()
endif()

if(ERGOHAND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ERGOHAND_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ERGOHAND_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(ERGOHAND_INSTALL)
  include(CMakePackageConfigHelpers)
  set(ERGOHAND_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/ergohand)
  install(DIRECTORY include/ergohand DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS ergohand EXPORT ergohandTargets)
  install(
    EXPORT ergohandTargets
    NAMESPACE ergohand::
    DESTINATION ${ERGOHAND_CMAKE_DIR})
  # The optimizer target in its own export set: the config loads it (and looks for NLopt)
  # only when it is wanted. Installed even when NLopt is absent here, so that the package
  # has the same files everywhere; the config then finds NLopt on the consumer's side.
  if(TARGET ergohand_optimizer)
    install(TARGETS ergohand_optimizer EXPORT ergohandOptimizerTargets)
    install(
      EXPORT ergohandOptimizerTargets
      NAMESPACE ergohand::
      DESTINATION ${ERGOHAND_CMAKE_DIR})
  endif()
  # ergohand::stats likewise: the config loads it (and looks for Boost) only when wanted.
  if(TARGET ergohand_stats)
    install(TARGETS ergohand_stats EXPORT ergohandStatsTargets)
    install(
      EXPORT ergohandStatsTargets
      NAMESPACE ergohand::
      DESTINATION ${ERGOHAND_CMAKE_DIR})
  endif()
  configure_package_config_file(cmake/ergohandConfig.cmake.in
                                ${CMAKE_CURRENT_BINARY_DIR}/ergohandConfig.cmake
                                INSTALL_DESTINATION ${ERGOHAND_CMAKE_DIR})
  write_basic_package_version_file(
    ${CMAKE_CURRENT_BINARY_DIR}/ergohandConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ergohandConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/ergohandConfigVersion.cmake
          DESTINATION ${ERGOHAND_CMAKE_DIR})
endif()
