cmake_minimum_required(VERSION 3.25)
project(rollsim VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ROLLSIM_WERROR "Treat compiler warnings as errors" ON)
option(ROLLSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROLLSIM_TESTS "Build the cmocka test suite" ON)
option(ROLLSIM_MPI "Spread sweeps, Monte Carlo and calibration over processes with Open MPI" OFF)
option(ROLLSIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; tools/fuzz)" OFF)

add_compile_options(-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(ROLLSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(ROLLSIM_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROLLSIM_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang-14 ...")
  endif()
  # Everything instrumented for coverage and checked by ASan + UBSan; only the targets link
  # libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(ROLLSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# Every dependency is a Debian 12 package; a missing one stops CMake with the package to install.
find_package(PkgConfig)
if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "pkg-config not found: apt-get install -y pkg-config")
endif()
macro(rollsim_require_pkg var module debian_package)
  pkg_check_modules(${var} QUIET IMPORTED_TARGET ${module})
  if(NOT ${var}_FOUND)
    message(FATAL_ERROR "${module} not found: apt-get install -y ${debian_package}")
  endif()
endmacro()
rollsim_require_pkg(ODE ode libode-dev)
rollsim_require_pkg(YAML yaml-0.1 libyaml-dev)
rollsim_require_pkg(CJSON libcjson libcjson-dev)
rollsim_require_pkg(NLOPT nlopt libnlopt-dev)
find_package(ccd CONFIG QUIET)   # libccd's config calls itself 2.0: ask for no version
if(NOT ccd_FOUND)
  message(FATAL_ERROR "libccd not found: apt-get install -y libccd-dev")
endif()
find_path(CSV_INCLUDE_DIR csv.h)
find_library(CSV_LIBRARY csv)
if(NOT CSV_INCLUDE_DIR OR NOT CSV_LIBRARY)
  message(FATAL_ERROR "libcsv not found: apt-get install -y libcsv-dev")
endif()
find_package(OpenMP QUIET)
if(NOT OpenMP_C_FOUND)
  message(FATAL_ERROR "OpenMP for C not found: apt-get install -y gcc (libgomp comes with it)")
endif()
rollsim_require_pkg(GSL gsl libgsl-dev)
rollsim_require_pkg(PLPLOT plplot libplplot-dev)   # rollsim plot (run time: plplot-driver-cairo)
find_library(MATH_LIBRARY m REQUIRED)

# The library: what the car is, what it rolls on, how it moves. Linked into the tool and the tests.
# Its layers, each using only those beneath it: sim/base/ (the YAML config tree, units, errors,
# the input domain) <- vehicle/, ground/ <- sim/ (the physics) <- tools/ (the command line).
file(GLOB ROLLSIM_LIB_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/sim/base/*.c ${CMAKE_SOURCE_DIR}/vehicle/*.c ${CMAKE_SOURCE_DIR}/ground/*.c
  ${CMAKE_SOURCE_DIR}/sim/*.c)
add_library(rollsim_core STATIC ${ROLLSIM_LIB_SOURCES})
# The free-body step reproduces ODE's rounding, which a fused multiply-add (-march with FMA, or
# -std=gnu17's default contraction) would change: sim/free_body.h.
set_source_files_properties(${CMAKE_SOURCE_DIR}/sim/free_body.c PROPERTIES COMPILE_OPTIONS
  -ffp-contract=off)
target_include_directories(rollsim_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(rollsim_core PUBLIC _DEFAULT_SOURCE
  ROLLSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(rollsim_core PUBLIC PkgConfig::ODE PkgConfig::YAML PkgConfig::CJSON
  PkgConfig::NLOPT PkgConfig::GSL ccd OpenMP::OpenMP_C ${MATH_LIBRARY})
if(ROLLSIM_MPI)
  find_package(MPI COMPONENTS C QUIET)
  if(NOT MPI_C_FOUND)
    message(FATAL_ERROR "Open MPI not found: apt-get install -y libopenmpi-dev openmpi-bin")
  endif()
  target_link_libraries(rollsim_core PUBLIC MPI::MPI_C)
  target_compile_definitions(rollsim_core PUBLIC ROLLSIM_WITH_MPI)
endif()

# Peers (tools/peers/): the default rollover in other engines, for `rollsim bench --peer`. Apart
# from the simulator; ODE always, MuJoCo when libmujoco-dev is installed (never required).
option(ROLLSIM_MUJOCO "Build the MuJoCo peer of rollsim bench when libmujoco-dev is found" ON)
add_library(rollsim_peers STATIC tools/peers/peer.c tools/peers/peer_hull.c tools/peers/peer_ode.c)
target_link_libraries(rollsim_peers PUBLIC rollsim_core)
if(ROLLSIM_MUJOCO)
  find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(MUJOCO_LIBRARY mujoco)
endif()
if(ROLLSIM_MUJOCO AND MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  message(STATUS "MuJoCo found (${MUJOCO_LIBRARY}): rollsim bench --peer mujoco is built in")
  target_sources(rollsim_peers PRIVATE tools/peers/peer_mujoco.c)
  target_include_directories(rollsim_peers SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(rollsim_peers PRIVATE ${MUJOCO_LIBRARY})
  target_compile_definitions(rollsim_peers PUBLIC ROLLSIM_WITH_MUJOCO)
else()
  message(STATUS "MuJoCo not built in (apt-get install -y libmujoco-dev for rollsim bench "
                 "--peer mujoco)")
endif()

# The command line, kept apart from its main() so the tests can drive the subcommands in-process.
file(GLOB ROLLSIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/*.c)
list(REMOVE_ITEM ROLLSIM_CLI_SOURCES ${CMAKE_SOURCE_DIR}/tools/main.c)
add_library(rollsim_cli STATIC ${ROLLSIM_CLI_SOURCES})
target_include_directories(rollsim_cli PUBLIC ${CSV_INCLUDE_DIR})
target_link_libraries(rollsim_cli PUBLIC rollsim_core rollsim_peers ${CSV_LIBRARY} PkgConfig::PLPLOT)
add_executable(rollsim tools/main.c)
target_link_libraries(rollsim PRIVATE rollsim_cli)

if(ROLLSIM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROLLSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
