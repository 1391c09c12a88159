# SPDX-License-Identifier: BSD-3-Clause
find_package(Catch2 2 REQUIRED CONFIG)
include(Catch)

add_library(ergohand_test_main STATIC main.cpp)
# Catch2's runner and assertion handling at -O1 in optimised builds: it compiles in about two
# thirds of the time of -O3, and the tests' assertions are not what they measure.
set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS $<$<NOT:$<CONFIG:Debug>>:-O1>)
target_link_libraries(ergohand_test_main PUBLIC Catch2::Catch2 ergohand::ergohand
                                                ergohand_dev_flags)
target_include_directories(ergohand_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# One executable per public header (CONTRIBUTING.md, "House style"); each TEST_CASE becomes a
# ctest test.
set(ERGOHAND_TESTS
    test_types
    test_anthropometry
    test_dh_chain
    test_arm_model
    test_impairment
    test_range_of_motion
    test_costs
    test_task
    test_problem
    test_optimizer
    test_bspline
    test_trajectory
    test_sincos
    test_dense_qp
    test_sqp
    test_filters
    test_metrics
    test_smoothness
    test_motion_metrics
    test_posture_fit
    test_xsens_protocol)
foreach(name IN LISTS ERGOHAND_TESTS)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ergohand_test_main)
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS core)
endforeach()
# Those of the posture fit and the motion metrics use the separately compiled instances
# (ergohand::compiled), the optimiser's those of ergohand::optimizer_compiled (NLopt); the
# others use the Eigen-only core.
target_link_libraries(test_posture_fit PRIVATE ergohand::compiled)
target_link_libraries(test_motion_metrics PRIVATE ergohand::compiled)
target_link_libraries(test_optimizer PRIVATE ergohand::optimizer_compiled)
# ERGOHAND_ASSERT's death tests: asserts on in every build type, in this executable only.
add_executable(test_asserts test_asserts.cpp)
target_link_libraries(test_asserts PRIVATE ergohand_test_main)
target_compile_definitions(test_asserts PRIVATE ERGOHAND_ENABLE_ASSERTS)
catch_discover_tests(test_asserts TEST_PREFIX "test_asserts:" PROPERTIES LABELS core)

# The checks of properties of the sources rather than of the build: no allocation on the hot
# paths, the umbrella header in two translation units of one program, every public header on
# its own. The sanitizer suite turns them off (scripts/test.sh); the Release suite runs them.
option(ERGOHAND_SOURCE_CHECKS "Build the allocation, ODR and headers-alone checks" ON)
if(ERGOHAND_SOURCE_CHECKS)
  # The allocation checks need Eigen's runtime malloc hook in that executable only, and their
  # own header-only instances. Four translation units (helpers/no_alloc.hpp first in each), so
  # that they compile in parallel.
  add_executable(test_no_alloc test_no_alloc.cpp test_no_alloc_fit.cpp test_no_alloc_motion.cpp
                               test_no_alloc_session.cpp)
  target_link_libraries(test_no_alloc PRIVATE ergohand_test_main ergohand::optimizer)
  target_compile_definitions(test_no_alloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  catch_discover_tests(test_no_alloc TEST_PREFIX "test_no_alloc:" PROPERTIES LABELS core)

  # ODR: two translation units that both include the umbrella header link into one program.
  add_executable(test_odr test_odr_a.cpp test_odr_b.cpp)
  target_link_libraries(test_odr PRIVATE ergohand_test_main ergohand::optimizer)
  catch_discover_tests(test_odr TEST_PREFIX "test_odr:" PROPERTIES LABELS structure)

  # Every public header compiles on its own: one generated translation unit per header, as
  # this repository's tests and programs see it (ERGOHAND_SEPARATE_COMPILATION: the optimiser's
  # members declared only, without NLopt's header); a header whose text depends on that macro
  # also as a header-only user sees it.
  file(GLOB_RECURSE ERGOHAND_PUBLIC_HEADERS CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/include/ergohand/*.hpp)
  # The umbrella only includes the others; test_odr compiles it alone (without precompiled
  # headers), in two translation units.
  list(FILTER ERGOHAND_PUBLIC_HEADERS EXCLUDE REGEX "/include/ergohand/ergohand\\.hpp$")
  set(ERGOHAND_HEADER_TUS "")
  foreach(header IN LISTS ERGOHAND_PUBLIC_HEADERS)
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/include ${header})
    string(MAKE_C_IDENTIFIER ${rel} id)
    set(twice "#include <${rel}>\n#include <${rel}>\n")
    set(separate "#define ERGOHAND_SEPARATE_COMPILATION\n${twice}")
    if(rel STREQUAL "ergohand/optimizer.hpp")
      string(APPEND separate "#ifdef NLOPT_H\n#error \"optimizer.hpp includes nlopt.h under "
             "ERGOHAND_SEPARATE_COMPILATION\"\n#endif\n")
    endif()
    set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_alone/${id})
    file(CONFIGURE OUTPUT ${tu}.cpp CONTENT "${separate}")
    list(APPEND ERGOHAND_HEADER_TUS ${tu}.cpp)
    file(STRINGS ${header} conditional REGEX "^#[ \t]*if.*ERGOHAND_SEPARATE_COMPILATION")
    if(conditional)
      file(CONFIGURE OUTPUT ${tu}_header_only.cpp CONTENT "${twice}")
      list(APPEND ERGOHAND_HEADER_TUS ${tu}_header_only.cpp)
    endif()
  endforeach()
  add_library(test_headers_alone OBJECT ${ERGOHAND_HEADER_TUS})
  target_link_libraries(test_headers_alone PRIVATE ergohand::optimizer ergohand::stats
                                                   ergohand_dev_flags)
  add_test(NAME structure:headers_compile_alone
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target test_headers_alone)
  set_tests_properties(structure:headers_compile_alone PROPERTIES LABELS structure)
endif()

option(ERGOHAND_BUILD_PACKAGE_TESTS "Test install, find_package and add_subdirectory" ON)
if(ERGOHAND_BUILD_PACKAGE_TESTS)
  add_subdirectory(package)
endif()

# The ergohand CLI against its contract, run as a child process. examples/ is added after
# tests/, so the binary is named through generator expressions rather than if(TARGET ...).
if(ERGOHAND_BUILD_EXAMPLES)
  find_package(nlohmann_json 3 REQUIRED CONFIG)
  # One executable per CLI command group; helpers/cli_runner.hpp spawns the binary.
  set(ERGOHAND_CLI_TESTS test_cli test_cli_stream test_cli_mvnx test_cli_metrics test_cli_plan
                         test_cli_contract)
  # Real Xsens recordings, kept outside the repository for licence reasons. Tests that need
  # them include tests/helpers/xsens_data.hpp, which makes a test case without the data exit
  # with ERGOHAND_SKIP_RETURN_CODE: ctest reports it as skipped, not passed.
  set(ergohand_xsens_default "")
  if(IS_DIRECTORY "${PROJECT_SOURCE_DIR}/../shared/data/xsens")
    get_filename_component(ergohand_xsens_default "${PROJECT_SOURCE_DIR}/../shared/data/xsens"
                           ABSOLUTE)
  endif()
  set(ERGOHAND_XSENS_DATA_DIR "${ergohand_xsens_default}"
      CACHE PATH "Folder of the Xsens sample recordings; empty: the tests that need them skip")
  set(ERGOHAND_SKIP_RETURN_CODE 4)  # ergohand::test::kSkipReturnCode
  add_library(ergohand_xsens_data INTERFACE)
  target_compile_definitions(
    ergohand_xsens_data INTERFACE ERGOHAND_XSENS_DATA_DIR="${ERGOHAND_XSENS_DATA_DIR}"
                                  CATCH_CONFIG_EXTERNAL_INTERFACES)  # for its Catch2 listener
  set(ERGOHAND_XSENS_DATA_TESTS test_cli_stream test_cli_mvnx test_xsens_mvnx)
  foreach(name IN LISTS ERGOHAND_CLI_TESTS)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ergohand_test_main ergohand::optimizer_compiled
                                          nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE ERGOHAND_CLI_PATH="$<TARGET_FILE:ergohand_cli>")
    add_dependencies(${name} ergohand_cli)
    set(properties LABELS cli)
    if(name IN_LIST ERGOHAND_XSENS_DATA_TESTS)
      target_link_libraries(${name} PRIVATE ergohand_xsens_data)
      list(APPEND properties SKIP_RETURN_CODE ${ERGOHAND_SKIP_RETURN_CODE})
    endif()
    catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES ${properties})
  endforeach()
  # The contract test compares docs/cli.md with --help.
  target_compile_definitions(test_cli_contract PRIVATE ERGOHAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # ergohand mvnx is checked against the library's own mapper; listen/replay use the adapter.
  target_link_libraries(test_cli_mvnx PRIVATE ergohand_xsens)
  target_link_libraries(test_cli_stream PRIVATE ergohand_xsens)
  # The Xsens adapter's headers (examples/xsens), on synthetic data and the recordings.
  set(ERGOHAND_XSENS_TESTS test_xsens_mvnx test_xsens_pose)
  foreach(name IN LISTS ERGOHAND_XSENS_TESTS)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ergohand_test_main ergohand_xsens ergohand_xsens_data
                                          ergohand::compiled)
    catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS xsens SKIP_RETURN_CODE
                         ${ERGOHAND_SKIP_RETURN_CODE})
  endforeach()
endif()

# The Panda adapter (examples/panda): kinematics, IK, controller, checks, motion, backends.
# examples/ is added after tests/: the condition cannot be if(TARGET ergohand_panda_core).
if(ERGOHAND_BUILD_EXAMPLES)
  set(ERGOHAND_PANDA_TESTS test_handover_target test_panda_controller test_panda_motion test_panda_kinematics test_panda_ik test_panda_dry test_panda_online)  # (panda tests)
  foreach(name IN LISTS ERGOHAND_PANDA_TESTS)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ergohand_test_main ergohand_panda_core)
    catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES LABELS panda)
  endforeach()
  # (panda sim tests)
  find_package(mujoco QUIET)  # the same condition as ergohand_panda_sim (examples/panda)
  if(mujoco_FOUND)
    add_executable(test_panda_sim test_panda_sim.cpp)
    target_include_directories(test_panda_sim PRIVATE ${PROJECT_SOURCE_DIR}/examples/quickstart)
    target_link_libraries(test_panda_sim PRIVATE ergohand_test_main ergohand_panda_sim
                                                 ergohand::optimizer_compiled)
    # -O1 in Debug: the linker keeps this unit's copies of the inline kinematics and Eigen code
    # that the -O1 libraries share with it; at -O0 the six simulated handovers take 63 s
    # instead of 9 s under the sanitizers, for 22 s less compilation.
    target_compile_options(test_panda_sim PRIVATE $<$<CONFIG:Debug>:-O1>)
    catch_discover_tests(test_panda_sim TEST_PREFIX "test_panda_sim:" PROPERTIES LABELS panda)
  endif()
  # (panda franka tests)
  # The franka backend's clean failure without a robot (docs/panda.md §8). examples/panda
  # finds libfranka the same way; without it one test reports the skip.
  find_package(Franka 0.9.2 EXACT QUIET)
  if(Franka_FOUND)
    add_executable(test_panda_franka test_panda_franka.cpp)
    target_link_libraries(test_panda_franka PRIVATE ergohand_test_main ergohand_panda_franka
                                                    Franka::Franka)  # franka_cycle.hpp
    catch_discover_tests(test_panda_franka TEST_PREFIX "test_panda_franka:" PROPERTIES LABELS
                         panda)
  else()
    add_test(NAME test_panda_franka:skipped
             COMMAND ${CMAKE_COMMAND} -E echo
                     "SKIPPED: libfranka 0.9.2 not found, the franka backend is not built")
    set_tests_properties(test_panda_franka:skipped PROPERTIES LABELS panda
                         SKIP_REGULAR_EXPRESSION "SKIPPED: libfranka")
  endif()
  # (panda cli tests)
  add_executable(test_cli_panda test_cli_panda.cpp)
  target_link_libraries(test_cli_panda PRIVATE ergohand_test_main ergohand::ergohand
                                               nlohmann_json::nlohmann_json)
  target_include_directories(test_cli_panda PRIVATE ${PROJECT_SOURCE_DIR}/examples)  # read_gains
  target_compile_definitions(
    test_cli_panda
    PRIVATE ERGOHAND_CLI_PATH="$<TARGET_FILE:ergohand_panda>"
            ERGOHAND_PANDA_HAVE_SIM=$<BOOL:$<TARGET_EXISTS:ergohand_panda_sim>>
            ERGOHAND_PANDA_HAVE_FRANKA=$<BOOL:$<TARGET_EXISTS:ergohand_panda_franka>>)
  add_dependencies(test_cli_panda ergohand_panda)
  # COST: ctest starts the costliest tests first (the end-to-end moves take 30-40 s under the
  # sanitizers; started last they would leave one core idle at the end of the run).
  catch_discover_tests(test_cli_panda TEST_PREFIX "test_cli_panda:" PROPERTIES LABELS "panda;cli"
                                                                              COST 100)
endif()

# (online O1)
# The online handover session (docs/online.md §1-§3); the paper's scenario from the quickstart.
add_executable(test_handover_session test_handover_session.cpp)
target_link_libraries(test_handover_session PRIVATE ergohand_test_main
                                                    ergohand::optimizer_compiled)
target_include_directories(test_handover_session PRIVATE ${PROJECT_SOURCE_DIR}/examples/quickstart)
catch_discover_tests(test_handover_session TEST_PREFIX "test_handover_session:"
                     PROPERTIES LABELS "core;online")
# (online O3)
# The online handover end to end (docs/online.md §5): synthetic MVN users over loopback against
# `ergohand listen` and `ergohand_panda handover`. In a sanitized build only when ergohand_panda
# has sanitizers of its own (ERGOHAND_SANITIZE_THREADS; in the sanitizer suite ThreadSanitizer
# watches the program's threads while this test, under ASan + UBSan, drives it).
if(ERGOHAND_BUILD_EXAMPLES AND (NOT ERGOHAND_SANITIZE OR ERGOHAND_SANITIZE_THREADS))
  add_executable(test_cli_panda_handover test_cli_panda_handover.cpp)
  target_link_libraries(test_cli_panda_handover PRIVATE ergohand_test_main ergohand_xsens
                                                        ergohand::compiled nlohmann_json::nlohmann_json)
  target_compile_definitions(
    test_cli_panda_handover
    PRIVATE ERGOHAND_CLI_PATH="$<TARGET_FILE:ergohand_panda>"
            ERGOHAND_MAIN_CLI_PATH="$<TARGET_FILE:ergohand_cli>"
            ERGOHAND_PANDA_HAVE_SIM=$<BOOL:$<TARGET_EXISTS:ergohand_panda_sim>>)
  add_dependencies(test_cli_panda_handover ergohand_panda ergohand_cli)
  catch_discover_tests(test_cli_panda_handover TEST_PREFIX "test_cli_panda_handover:"
                       PROPERTIES LABELS "panda;cli;online" COST 100)
endif()
# (report tests)
# `ergohand report` (docs/report.md): the geometry, sizes and bad inputs without a browser, then
# headless Chromium (Debian `chromium`; absent: the browser tests report "Skipped").
if(ERGOHAND_BUILD_EXAMPLES)
  find_program(ERGOHAND_CHROMIUM NAMES chromium chromium-browser)
  if(NOT ERGOHAND_CHROMIUM)
    set(ERGOHAND_CHROMIUM "")
  endif()
  foreach(name IN ITEMS test_cli_report test_report_browser)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE ergohand_test_main ergohand::ergohand
                                          nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE ERGOHAND_CLI_PATH="$<TARGET_FILE:ergohand_cli>")
    add_dependencies(${name} ergohand_cli)
  endforeach()
  catch_discover_tests(test_cli_report TEST_PREFIX "test_cli_report:" PROPERTIES LABELS cli)
  target_compile_definitions(test_report_browser PRIVATE ERGOHAND_CHROMIUM="${ERGOHAND_CHROMIUM}"
                                                         ERGOHAND_BUILD_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(test_report_browser TEST_PREFIX "test_report_browser:" PROPERTIES LABELS
                       "cli;browser" SKIP_RETURN_CODE 4 TIMEOUT 300)
endif()
# (stats tests)
# ergohand::stats (docs/stats.md) against published reference values.
add_executable(test_stats test_stats.cpp)
target_link_libraries(test_stats PRIVATE ergohand_test_main ergohand::stats_compiled)
catch_discover_tests(test_stats TEST_PREFIX "test_stats:" PROPERTIES LABELS core)
# `ergohand stats` end to end, against the library on the same trials.
if(ERGOHAND_BUILD_EXAMPLES)
  add_executable(test_cli_stats test_cli_stats.cpp)
  target_link_libraries(test_cli_stats PRIVATE ergohand_test_main ergohand::stats_compiled
                                               nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli_stats PRIVATE ERGOHAND_CLI_PATH="$<TARGET_FILE:ergohand_cli>")
  add_dependencies(test_cli_stats ergohand_cli)
  catch_discover_tests(test_cli_stats TEST_PREFIX "test_cli_stats:" PROPERTIES LABELS cli)
endif()
# (study tests)
# The in-silico HP-versus-RP study (docs/study.md); `ergohand study` end to end.
add_executable(test_study test_study.cpp)
target_link_libraries(test_study PRIVATE ergohand_test_main ergohand::optimizer_compiled)
catch_discover_tests(test_study TEST_PREFIX "test_study:" PROPERTIES LABELS core)
if(ERGOHAND_BUILD_EXAMPLES)
  add_executable(test_cli_study test_cli_study.cpp)
  target_link_libraries(test_cli_study PRIVATE ergohand_test_main ergohand::optimizer_compiled
                                               nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli_study PRIVATE ERGOHAND_CLI_PATH="$<TARGET_FILE:ergohand_cli>"
                                                    ERGOHAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cli_study ergohand_cli)
  catch_discover_tests(test_cli_study TEST_PREFIX "test_cli_study:" PROPERTIES LABELS cli)
endif()
# (tuning tests)
# compare_solvers' tuning of its baselines (benchmarks/tuning.hpp: plain data, no ALGLIB).
add_executable(test_solver_tuning test_solver_tuning.cpp)
target_include_directories(test_solver_tuning PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
target_link_libraries(test_solver_tuning PRIVATE ergohand_test_main)
catch_discover_tests(test_solver_tuning TEST_PREFIX "test_solver_tuning:" PROPERTIES LABELS core)

# -O1 in Debug for the tests whose cases run long loops of inline Eigen code: under the
# sanitizers at -O0 the cases of test_trajectory took 25.5 s instead of 2.3 s and those of
# test_panda_motion 12.7 s instead of 1.2 s, for 8.6 s and 4.4 s more compilation (Clang 14).
set(ergohand_debug_o1_tests test_trajectory test_panda_motion)
foreach(name IN LISTS ergohand_debug_o1_tests)
  if(TARGET ${name})  # test_panda_motion exists only with ERGOHAND_BUILD_EXAMPLES
    target_compile_options(${name} PRIVATE $<$<CONFIG:Debug>:-O1>)
  endif()
endforeach()

# Catch2 and Eigen precompiled once and shared by the test executables with the same flags
# (about 1.5-2.5 s less per translation unit; docs/performance.md, "CI build time"). Not
# shared with test_no_alloc (its eigen_assert must precede Eigen), test_odr (it checks that
# the umbrella header compiles on its own), the executables that define
# CATCH_CONFIG_EXTERNAL_INTERFACES (ergohand_xsens_data), or main.cpp.
# ergohand's own headers stay out: their template instantiations are made at the end of each
# translation unit, which a precompiled header does not save.
option(ERGOHAND_TEST_PCH "Precompile Catch2 and Eigen for the test executables" ON)
if(ERGOHAND_TEST_PCH)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp
       CONTENT "// The precompiled headers of the tests; no code.\n")
  add_library(ergohand_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp)
  target_link_libraries(ergohand_test_pch PRIVATE ergohand_test_main)
  target_precompile_headers(
    ergohand_test_pch PRIVATE <catch2/catch.hpp> <Eigen/Core> <Eigen/Geometry> <random> <string>
    <vector>)
  set(ergohand_pch_users
      ${ERGOHAND_TESTS}
      ${ERGOHAND_CLI_TESTS}
      ${ERGOHAND_PANDA_TESTS}
      test_cli_panda
      test_handover_session
      test_cli_panda_handover
      test_cli_report
      test_report_browser
      test_stats
      test_cli_stats
      test_study
      test_cli_study
      test_solver_tuning)
  # Also not: the tests that define EIGEN_RUNTIME_NO_MALLOC before Eigen, and those built at
  # -O1 in Debug, unlike the precompiled header (test_panda_sim and ergohand_debug_o1_tests).
  list(REMOVE_ITEM ergohand_pch_users test_no_alloc ${ERGOHAND_XSENS_DATA_TESTS}
       test_panda_controller test_panda_kinematics ${ergohand_debug_o1_tests})
  foreach(name IN LISTS ergohand_pch_users)
    if(TARGET ${name})  # the example-program tests exist only with ERGOHAND_BUILD_EXAMPLES
      target_precompile_headers(${name} REUSE_FROM ergohand_test_pch)
    endif()
  endforeach()
endif()
