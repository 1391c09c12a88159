# SPDX-License-Identifier: BSD-3-Clause
# Small single-feature programs (README, "Examples"). The test suite builds and runs each one
# (label `examples`); a program that needs data the build does not have exits with 77, which
# ctest reports as skipped.
set(ERGOHAND_BASICS
    01_forward_kinematics
    02_solve
    03_online_resolve
    04_trajectory_1khz
    05_motion_metrics
    06_read_mvnx)
# Only the two that solve need ergohand::optimizer (NLopt); the others need Eigen alone.
set(ERGOHAND_BASICS_SOLVING 02_solve 03_online_resolve)
foreach(name IN LISTS ERGOHAND_BASICS)
  set(library ergohand::ergohand)
  if(name IN_LIST ERGOHAND_BASICS_SOLVING)
    set(library ergohand::optimizer)
  endif()
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp OR NOT TARGET ${library})
    continue()
  endif()
  add_executable(ergohand_basics_${name} ${name}.cpp)
  target_link_libraries(ergohand_basics_${name} PRIVATE ${library} ergohand_dev_flags)
  set_target_properties(ergohand_basics_${name} PROPERTIES OUTPUT_NAME ${name})
endforeach()
target_compile_definitions(ergohand_basics_05_motion_metrics
                           PRIVATE ERGOHAND_BASICS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(ergohand_basics_06_read_mvnx PRIVATE ergohand_xsens)

if(ERGOHAND_BUILD_TESTS)
  # The MVNX reader runs on a sample recording when the Xsens data folder is configured
  # (ERGOHAND_XSENS_DATA_DIR); without it the program exits with 77 and the test is skipped.
  set(ERGOHAND_BASICS_MVNX "")
  if(ERGOHAND_XSENS_DATA_DIR AND EXISTS "${ERGOHAND_XSENS_DATA_DIR}/test_mocap.mvnx")
    set(ERGOHAND_BASICS_MVNX "${ERGOHAND_XSENS_DATA_DIR}/test_mocap.mvnx")
  endif()
  foreach(name IN LISTS ERGOHAND_BASICS)
    if(NOT TARGET ergohand_basics_${name})
      continue()
    endif()
    set(args "")
    if(name STREQUAL "06_read_mvnx")
      set(args ${ERGOHAND_BASICS_MVNX})
    endif()
    add_test(NAME examples:${name} COMMAND ergohand_basics_${name} ${args})
    set_tests_properties(examples:${name} PROPERTIES LABELS examples SKIP_RETURN_CODE 77)
  endforeach()
endif()
