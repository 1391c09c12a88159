# SPDX-License-Identifier: BSD-3-Clause
# Google Benchmark microbenchmarks (Debian libbenchmark-dev), one bench_<concept>.cpp each,
# and compare_solvers, the side-by-side run against ALGLIB (the paper's solver) and NLopt's
# AUGLAG. Run them from a Release build; docs/performance.md has the commands and numbers.
find_package(benchmark REQUIRED CONFIG)

# The paper's scenario (examples/quickstart) and the random problems of the tests.
add_library(ergohand_bench_common INTERFACE)
target_include_directories(ergohand_bench_common INTERFACE ${PROJECT_SOURCE_DIR}/tests
                                                           ${PROJECT_SOURCE_DIR}/examples/quickstart)
# Header-only, as users build by default: separately compiled, the solves of bench_optimizer were
# about 3 % slower (docs/performance.md, "Separate compilation").
target_link_libraries(ergohand_bench_common INTERFACE ergohand::optimizer ergohand_dev_flags)

set(ERGOHAND_BENCHMARKS bench_kinematics bench_problem bench_optimizer bench_posture_fit bench_trajectory)
foreach(name IN LISTS ERGOHAND_BENCHMARKS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ergohand_bench_common benchmark::benchmark)
endforeach()

# The Panda adapter (examples/panda): FK, IK, one control step; the simulation's real-time ratio.
if(TARGET ergohand_panda_core)
  # (panda benchmarks)
  add_executable(bench_panda bench_panda.cpp)  # FK, Jacobian, IK (p50/p99, success rate)
  target_link_libraries(bench_panda PRIVATE ergohand_bench_common ergohand_panda_core
                                            benchmark::benchmark)
  if(ERGOHAND_BUILD_TESTS)
    add_test(NAME benchmark:bench_panda COMMAND bench_panda --benchmark_min_time=0.001)
    set_tests_properties(benchmark:bench_panda PROPERTIES LABELS benchmark)
  endif()
  if(TARGET ergohand_panda_sim)  # the sim's control cycle and real-time ratio (MuJoCo)
    add_executable(bench_panda_sim bench_panda_sim.cpp)
    target_link_libraries(bench_panda_sim PRIVATE ergohand_bench_common ergohand_panda_sim
                                                  benchmark::benchmark)
    if(ERGOHAND_BUILD_TESTS)
      add_test(NAME benchmark:bench_panda_sim COMMAND bench_panda_sim --benchmark_min_time=0.001)
      set_tests_properties(benchmark:bench_panda_sim PROPERTIES LABELS benchmark)
    endif()
  endif()
endif()

# Orocos KDL (LGPL, optional): the peer of the kinematics benchmark.
find_package(orocos_kdl CONFIG QUIET)
if(orocos_kdl_FOUND)
  target_compile_definitions(bench_kinematics PRIVATE ERGOHAND_HAVE_KDL)
  target_include_directories(bench_kinematics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(bench_kinematics PRIVATE ${orocos_kdl_LIBRARIES})
else()
  message(STATUS "ergohand: Orocos KDL not found (liborocos-kdl-dev); bench_kinematics runs without it")
endif()

# ALGLIB (GPL, optional, never linked into the library): Debian's libalglib-dev has no CMake
# config, so the header and library are found by hand.
find_path(ALGLIB_INCLUDE_DIR optimization.h PATH_SUFFIXES libalglib)
find_library(ALGLIB_LIBRARY alglib)
if(ALGLIB_INCLUDE_DIR AND ALGLIB_LIBRARY)
  add_executable(compare_solvers compare_solvers.cpp)
  target_include_directories(compare_solvers SYSTEM PRIVATE ${ALGLIB_INCLUDE_DIR})
  target_link_libraries(compare_solvers PRIVATE ergohand_bench_common ${ALGLIB_LIBRARY})
else()
  message(STATUS "ergohand: ALGLIB not found (libalglib-dev); compare_solvers is not built")
endif()

# (online O1)
# The online session: the solver thread's warm solve against the 1 ms budget, one step(), the
# hand-off (docs/online.md, docs/performance.md).
add_executable(bench_online bench_online.cpp)
target_link_libraries(bench_online PRIVATE ergohand_bench_common benchmark::benchmark)
list(APPEND ERGOHAND_BENCHMARKS bench_online)
# (online O3)
# The online handover's latency and overruns over a 60 s sim session (docs/online.md §5,
# docs/performance.md "The online session end to end"): a plain program driving
# ergohand_panda handover, not a Google Benchmark, and not in the smoke-test list (it runs for
# a minute).
if(TARGET ergohand_panda AND TARGET ergohand_xsens)
  find_package(nlohmann_json 3 REQUIRED CONFIG)
  add_executable(bench_online_session bench_online_session.cpp)
  target_link_libraries(bench_online_session PRIVATE ergohand_bench_common ergohand_xsens
                                                     ergohand_panda_core nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_online_session
                             PRIVATE ERGOHAND_PANDA_PATH="$<TARGET_FILE:ergohand_panda>")
  add_dependencies(bench_online_session ergohand_panda)
endif()

# With the test suite, every benchmark also runs once, briefly, as a smoke test (it must not
# crash or fail its own start-up checks, e.g. the KDL chain agreeing with ergohand's).
if(ERGOHAND_BUILD_TESTS)
  foreach(name IN LISTS ERGOHAND_BENCHMARKS)
    add_test(NAME benchmark:${name} COMMAND ${name} --benchmark_min_time=0.001)
    set_tests_properties(benchmark:${name} PROPERTIES LABELS benchmark)
  endforeach()
  if(TARGET compare_solvers)
    add_test(NAME benchmark:compare_solvers COMMAND compare_solvers 20)
    set_tests_properties(benchmark:compare_solvers PROPERTIES LABELS benchmark)
  endif()
endif()
