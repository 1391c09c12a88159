# SPDX-License-Identifier: BSD-3-Clause
# The Panda adapter (docs/panda.md): the Panda's kinematics and IK, the Cartesian impedance
# law, the command-stream checks, the move planner and three backends behind one interface
# (dry: kinematic; sim: MuJoCo 2.2.2; franka: libfranka 0.9.2, optional), and the executable
# ergohand_panda. Static libraries: the core (IK, impedance law, move planner) and the backends
# that link a simulator or libfranka; the kinematics, checks and dry backend are header-only.

# Every library here is built once per set of sanitizers (ergohand_library_variants, top-level
# CMakeLists.txt): <name> with ergohand_dev_flags, for the tests, and when
# ERGOHAND_SANITIZE_THREADS gives ergohand_panda other sanitizers, a second one,
# <name>_threads, with those, for ergohand_panda (one process, one set of sanitizers).
# ergohand_panda_library(<name> <link> <sources>...) makes them; ERGOHAND_PANDA_<name>_LIB
# names the one the program links.
function(ergohand_panda_library name link)
  foreach(flags IN LISTS ergohand_library_variants)
    ergohand_library_suffix(${flags} suffix)
    add_library(${name}${suffix} STATIC ${ARGN})
    target_link_libraries(${name}${suffix} PRIVATE ${flags})
    if(name STREQUAL "ergohand_panda_core")
      target_include_directories(${name}${suffix} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
      target_link_libraries(${name}${suffix} PUBLIC ergohand::ergohand)
    else()
      target_link_libraries(${name}${suffix} PUBLIC ergohand_panda_core${suffix} PRIVATE ${link})
    endif()
    # The 1 kHz loop (Eigen, the impedance law, the move's sampling) at -O0 runs slower than
    # real time under the sanitizers; -O1 keeps them effective (docs/panda.md §7.4).
    target_compile_options(${name}${suffix} PRIVATE $<$<CONFIG:Debug>:-O1>)
    set(ERGOHAND_PANDA_${name}_LIB ${name}${suffix} PARENT_SCOPE)
  endforeach()
endfunction()

# --- Kinematics, IK, controller, checks, motion, dry backend ---------------------------------
# The IK, the impedance law and the move planner are compiled once here (their Eigen code
# costs 10-40 s of compilation in every unit that would include it; docs/performance.md, "CI
# build time"); the kinematics, the checks and the dry backend are header-only.
ergohand_panda_library(ergohand_panda_core "" controller.cpp ik.cpp motion.cpp)

# --- sim: MuJoCo 2.2.2 (Debian libmujoco-dev + libqhull-dev) ---------------------------------
# (sim section)
find_package(mujoco QUIET)
if(mujoco_FOUND)
  ergohand_panda_library(ergohand_panda_sim mujoco::mujoco sim/panda_sim.cpp sim/sim_backend.cpp)
else()
  message(STATUS "ergohand: MuJoCo not found (libmujoco-dev, libqhull-dev): the sim backend and its tests are skipped")
endif()

# --- franka: libfranka 0.9.2, optional -------------------------------------------------------
# (franka section)
# Only 0.9.2 speaks to the Panda (docs/panda.md §8); its version file accepts any 0.x, hence
# EXACT. scripts/install-libfranka.sh installs it; pass -DCMAKE_PREFIX_PATH=<its prefix>.
find_package(Franka 0.9.2 EXACT QUIET)
if(Franka_FOUND)
  ergohand_panda_library(ergohand_panda_franka Franka::Franka franka/franka_backend.cpp)
  message(STATUS "ergohand: the franka backend is built against libfranka ${Franka_VERSION} (${Franka_DIR})")
else()
  message(STATUS "ergohand: libfranka 0.9.2 not found: the franka backend and its tests are skipped (scripts/install-libfranka.sh, then -DCMAKE_PREFIX_PATH=<prefix>)")
endif()

# --- The executable ergohand_panda -----------------------------------------------------------
# (executable section)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 2 REQUIRED CONFIG)
# The online handover in its own translation unit (commands/handover.cpp; docs/online.md §4).
add_executable(ergohand_panda main.cpp commands/handover.cpp)
# examples/ on the include path: the JSON readers, the error line and the I/O of examples/cli.
target_include_directories(ergohand_panda PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The optimiser, compiled once (ergohand::optimizer_compiled), with this program's sanitizers.
target_link_libraries(ergohand_panda PRIVATE ${ERGOHAND_PANDA_ergohand_panda_core_LIB}
                                             ergohand_optimizer_compiled_threads
                                             nlohmann_json::nlohmann_json CLI11::CLI11
                                             ergohand_xsens ergohand_threads_dev_flags)
# The tests run this program's moves and online sessions in real time; at -O0 under the
# sanitizers they are several times slower than that. -O1 keeps the sanitizers effective.
target_compile_options(ergohand_panda PRIVATE $<$<CONFIG:Debug>:-O1>)
if(TARGET ergohand_panda_sim)
  target_link_libraries(ergohand_panda PRIVATE ${ERGOHAND_PANDA_ergohand_panda_sim_LIB})
  target_compile_definitions(ergohand_panda PRIVATE ERGOHAND_PANDA_HAVE_SIM=1)
endif()
if(TARGET ergohand_panda_franka)
  target_link_libraries(ergohand_panda PRIVATE ${ERGOHAND_PANDA_ergohand_panda_franka_LIB})
  target_compile_definitions(ergohand_panda PRIVATE ERGOHAND_PANDA_HAVE_FRANKA=1)
endif()
