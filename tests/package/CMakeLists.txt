# SPDX-License-Identifier: BSD-3-Clause
# Packaging: install into a scratch prefix and consume it with find_package, and consume the
# source tree with add_subdirectory. Each builds and runs a small downstream program; the
# *_core variants do so as a user without NLopt (find_package(NLopt) disabled), with the
# Eigen-only target ergohand::ergohand.
set(work ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME package:install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${work}/prefix)
add_test(NAME package:find_package
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/find_package
                 ${work}/find_package --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${work}/prefix
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} --test-command
                 ${CMAKE_CTEST_COMMAND} --output-on-failure)
add_test(NAME package:find_package_core
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
                 ${CMAKE_CURRENT_SOURCE_DIR}/find_package_core ${work}/find_package_core
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${work}/prefix
                 -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=TRUE
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} --test-command consumer_core)
add_test(NAME package:add_subdirectory_core
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
                 ${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory_core ${work}/add_subdirectory_core
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DERGOHAND_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DCMAKE_DISABLE_FIND_PACKAGE_NLopt=TRUE
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} --test-command consumer_core)
add_test(NAME package:add_subdirectory
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
                 ${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory ${work}/add_subdirectory
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DERGOHAND_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} --test-command consumer)
set_tests_properties(package:install PROPERTIES FIXTURES_SETUP ergohand_installed LABELS package)
set_tests_properties(package:find_package PROPERTIES FIXTURES_REQUIRED ergohand_installed
                                                     LABELS package)
set_tests_properties(package:find_package_core PROPERTIES FIXTURES_REQUIRED ergohand_installed
                                                          LABELS package)
set_tests_properties(package:add_subdirectory package:add_subdirectory_core PROPERTIES LABELS
                                                                                  package)
