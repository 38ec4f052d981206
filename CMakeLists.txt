cmake_minimum_required(VERSION 3.25)
project(kpo VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Knot planning from observation: header-only C++20")

# A compiler cache outside the build tree keeps repeated builds (CI, fresh clones) short. Only
# for kpo's own build, never for a consumer's: set CMAKE_CXX_COMPILER_LAUNCHER to override.
if(PROJECT_IS_TOP_LEVEL AND NOT DEFINED CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(KPO_CCACHE ccache)
  if(KPO_CCACHE)
    # base_dir = this source tree: ccache hashes paths inside it relative to the build directory,
    # so two clones at different places (a CI checkout, a worktree) share cache entries. With -g
    # ccache also hashes the working directory (the absolute build directory) unless told not
    # to (hash_dir, off here): without that a clone elsewhere hits nothing.
    set(CMAKE_CXX_COMPILER_LAUNCHER
        ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${KPO_CCACHE})
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(KPO_BUILD_TESTS "Build kpo's tests" ${PROJECT_IS_TOP_LEVEL})
option(KPO_BUILD_EXAMPLES "Build kpo's examples and the kpo tool" ${PROJECT_IS_TOP_LEVEL})
option(KPO_BUILD_BENCHMARKS "Build kpo's benchmarks (needs Google Benchmark)" OFF)
option(KPO_SANITIZE "Build tests and examples with ASan + UBSan" OFF)
option(KPO_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# --- the library: header-only, warnings stay off the exported target -----------------------
# The library target is kpo_lib (exported as kpo::kpo) so that the name `kpo` is free for the
# command-line tool (docs/cli.md).
add_library(kpo_lib INTERFACE)
add_library(kpo::kpo ALIAS kpo_lib)
set_target_properties(kpo_lib PROPERTIES EXPORT_NAME kpo)
target_compile_features(kpo_lib INTERFACE cxx_std_20)
target_include_directories(kpo_lib INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kpo_lib INTERFACE Eigen3::Eigen)

# Optional PNG I/O (kpo/io/png.hpp): kpo::png adds libpng to kpo::kpo.
find_package(PNG QUIET)
if(PNG_FOUND)
  add_library(kpo_png INTERFACE)
  add_library(kpo::png ALIAS kpo_png)
  set_target_properties(kpo_png PROPERTIES EXPORT_NAME png)
  target_link_libraries(kpo_png INTERFACE kpo_lib PNG::PNG)
  set(KPO_HAVE_PNG ON)
endif()

# Optional JSON I/O (kpo/io/json.hpp: plans, cameras, K-data): kpo::json adds nlohmann_json.
find_package(nlohmann_json 3.10 QUIET)
if(nlohmann_json_FOUND)
  add_library(kpo_json INTERFACE)
  add_library(kpo::json ALIAS kpo_json)
  set_target_properties(kpo_json PROPERTIES EXPORT_NAME json)
  target_link_libraries(kpo_json INTERFACE kpo_lib nlohmann_json::nlohmann_json)
  set(KPO_HAVE_JSON ON)
endif()

# Optional MuJoCo world (kpo/sim/mujoco/*.hpp, docs/simulation.md): kpo::mujoco adds MuJoCo 2.2.
find_package(mujoco QUIET)
if(mujoco_FOUND AND TARGET mujoco::mujoco)
  add_library(kpo_mujoco INTERFACE)
  add_library(kpo::mujoco ALIAS kpo_mujoco)
  set_target_properties(kpo_mujoco PROPERTIES EXPORT_NAME mujoco)
  target_link_libraries(kpo_mujoco INTERFACE kpo_lib mujoco::mujoco)
  set(KPO_HAVE_MUJOCO ON)
endif()

# --- developer flags for the project's own targets (not installed) -------------------------
add_library(kpo_dev_flags INTERFACE)
target_compile_options(kpo_dev_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  # GCC 12-13 report -Wrestrict inside libstdc++'s std::string at -O3 (GCC bug 105329, a false
  # positive in operator+ of short strings); the release preset builds with -O3 and -Werror.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,14>>:-Wno-restrict>
  # GCC's -Wmaybe-uninitialized at -O3 flags std::optional<Eigen::Matrix> members read only when
  # engaged (a known false positive of its inliner); the dev and ASan builds keep the warning.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<CONFIG:Release>>:-Wno-maybe-uninitialized>)
target_compile_definitions(kpo_dev_flags INTERFACE $<$<NOT:$<CONFIG:Release>>:KPO_ENABLE_ASSERTS>)
if(KPO_SANITIZE)
  target_compile_options(kpo_dev_flags INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(kpo_dev_flags INTERFACE -fsanitize=address,undefined)
endif()

# Where the optional shared data sets live (tests that use them skip when absent).
set(KPO_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Optional external data (knotinfo/, real-rope/); tests skip when absent")

if(KPO_BUILD_TESTS)
  enable_testing()  # before examples/, which registers every example as a test
endif()
if(KPO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(KPO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(KPO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# Fuzzers (scripts/fuzz.sh): libFuzzer comes with clang only; they need libpng and nlohmann_json.
if(KPO_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KPO_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(NOT (KPO_HAVE_PNG AND KPO_HAVE_JSON))
    message(FATAL_ERROR "KPO_BUILD_FUZZERS needs libpng and nlohmann_json")
  endif()
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

# --- install and export --------------------------------------------------------------------
set(KPO_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/kpo)
install(TARGETS kpo_lib EXPORT kpoTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT kpoTargets NAMESPACE kpo:: DESTINATION ${KPO_CMAKE_DIR})
# Each optional target is a package component with its own export file, so that a consumer's
# find_package(kpo) looks for libpng, nlohmann_json or MuJoCo only when it asks for that
# component (cmake/kpoConfig.cmake.in; docs/architecture.md#cmake-targets).
set(KPO_BUILT_COMPONENTS "")
foreach(_kpo_comp IN ITEMS png json mujoco)
  if(TARGET kpo_${_kpo_comp})
    install(TARGETS kpo_${_kpo_comp} EXPORT kpo-${_kpo_comp}-targets)
    install(EXPORT kpo-${_kpo_comp}-targets NAMESPACE kpo:: DESTINATION ${KPO_CMAKE_DIR}
            FILE kpo-${_kpo_comp}-targets.cmake)
    list(APPEND KPO_BUILT_COMPONENTS ${_kpo_comp})
  endif()
endforeach()
configure_package_config_file(cmake/kpoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/kpoConfig.cmake INSTALL_DESTINATION ${KPO_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/kpoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/kpoConfig.cmake ${PROJECT_BINARY_DIR}/kpoConfigVersion.cmake
  DESTINATION ${KPO_CMAKE_DIR})
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/kpo)
