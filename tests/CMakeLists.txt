# One Catch2 executable per layer: tests/<layer>/*_test.cpp (globbed, so adding a test file
# needs no CMake edit). Each case is registered with CTest by catch_discover_tests.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Optional OpenCV: the cv::Mat adapter (kpo/vision/opencv.hpp) is built and tested only with it.
include(${PROJECT_SOURCE_DIR}/cmake/kpoOpenCV.cmake)

add_library(kpo_catch_main OBJECT main.cpp)
target_link_libraries(kpo_catch_main PUBLIC Catch2::Catch2)
# The data folders reach the tests through data_paths.hpp, compiled once here (not as -D flags
# on every test TU, which would key the compiler cache on the clone's path).
add_library(kpo_test_paths OBJECT data_paths.cpp)
target_compile_definitions(kpo_test_paths PRIVATE
  KPO_SHARED_DATA_DIR="${KPO_SHARED_DATA_DIR}"
  KPO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(kpo_test_paths PRIVATE kpo_dev_flags)

set(KPO_TEST_LAYERS core topology geometry vision planning manipulation robot execution sim io)
if(TARGET kpo::mujoco)
  list(APPEND KPO_TEST_LAYERS mujoco)  # tests/mujoco/ exists only with MuJoCo
endif()
foreach(layer IN LISTS KPO_TEST_LAYERS)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(NOT _srcs)
    continue()
  endif()
  set(_exe kpo_test_${layer})
  add_executable(${_exe} ${_srcs} $<TARGET_OBJECTS:kpo_catch_main>
                 $<TARGET_OBJECTS:kpo_test_paths>)
  target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_exe} PRIVATE kpo::kpo kpo_dev_flags Catch2::Catch2)
  if(TARGET kpo::png)
    target_link_libraries(${_exe} PRIVATE kpo::png)
  endif()
  if(TARGET kpo::json)
    target_link_libraries(${_exe} PRIVATE kpo::json)
  endif()
  if(TARGET kpo_test_support)
    target_link_libraries(${_exe} PRIVATE kpo_test_support)
  endif()
  catch_discover_tests(${_exe} TEST_PREFIX "${layer}: " PROPERTIES LABELS ${layer})
  add_test(NAME names.${layer} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${_exe}>
           -P ${CMAKE_CURRENT_SOURCE_DIR}/names/check_test_names.cmake)
endforeach()

if(TARGET kpo_test_mujoco)
  target_link_libraries(kpo_test_mujoco PRIVATE kpo::mujoco)
endif()

if(KPO_OPENCV_FOUND AND TARGET kpo_test_vision)
  target_link_libraries(kpo_test_vision PRIVATE opencv_core opencv_imgproc)
  target_compile_definitions(kpo_test_vision PRIVATE KPO_HAVE_OPENCV)
endif()

# Header hygiene is a property of the sources, not of the build flags: checked by the dev build
# only, not again under the sanitizers (it would add a hundred TUs to that build).
if(NOT KPO_SANITIZE)
  # Header hygiene: every public header compiles on its own (one generated TU per header).
  file(GLOB_RECURSE _headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
       ${PROJECT_SOURCE_DIR}/include/kpo/*.hpp)
  set(_hygiene_srcs)
  foreach(h IN LISTS _headers)
    # Headers of optional adapters compile only when their dependency is found.
    if(h MATCHES "opencv" AND NOT TARGET opencv_core)
      continue()
    endif()
    if(h MATCHES "io/(png|report_html)" AND NOT TARGET kpo::png)
      continue()
    endif()
    if(h MATCHES "io/json" AND NOT TARGET kpo::json)
      continue()
    endif()
    if(h MATCHES "sim/mujoco" AND NOT TARGET kpo::mujoco)
      continue()
    endif()
    if(h STREQUAL "kpo/io.hpp" AND NOT (TARGET kpo::png AND TARGET kpo::json))
      continue()
    endif()
    string(MAKE_C_IDENTIFIER "${h}" _id)
    set(_tu ${CMAKE_CURRENT_BINARY_DIR}/hygiene/${_id}.cpp)
    file(CONFIGURE OUTPUT ${_tu} CONTENT "#include <${h}>\n#include <${h}>\n")
    list(APPEND _hygiene_srcs ${_tu})
    string(APPEND _all_headers "#include <${h}>\n")
  endforeach()
  # ... and all of them together (two headers once defined the same detail:: helper).
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/hygiene/all_headers.cpp CONTENT "${_all_headers}")
  list(APPEND _hygiene_srcs ${CMAKE_CURRENT_BINARY_DIR}/hygiene/all_headers.cpp)
  add_library(kpo_header_hygiene OBJECT ${_hygiene_srcs})
  target_link_libraries(kpo_header_hygiene PRIVATE kpo::kpo kpo_dev_flags)
  # kpo/testing/catch2.hpp includes <catch2/catch.hpp>; Catch2 is required here anyway.
  target_link_libraries(kpo_header_hygiene PRIVATE Catch2::Catch2)
  if(TARGET kpo::png)
    target_link_libraries(kpo_header_hygiene PRIVATE kpo::png)
  endif()
  if(TARGET kpo::json)
    target_link_libraries(kpo_header_hygiene PRIVATE kpo::json)
  endif()
  if(TARGET kpo::mujoco)
    target_link_libraries(kpo_header_hygiene PRIVATE kpo::mujoco)
  endif()
  if(TARGET opencv_core)
    target_link_libraries(kpo_header_hygiene PRIVATE opencv_core opencv_imgproc)
  endif()
endif()

# The consumers build through the same compiler cache as kpo (base_dir: this source tree, which
# holds their sources and the install prefix), so an unchanged consumer is not compiled again.
set(_kpo_consumer_launcher)
set(_kpo_consumer_env)
if(KPO_CCACHE)
  set(_kpo_consumer_launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${KPO_CCACHE})
  set(_kpo_consumer_env ENVIRONMENT CCACHE_BASEDIR=${PROJECT_SOURCE_DIR})
endif()
# Packaging: install into the build tree, then build a find_package consumer against it.
add_test(NAME package.install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR}
          --prefix ${CMAKE_CURRENT_BINARY_DIR}/package-prefix)
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP kpo_installed LABELS package)
add_test(NAME package.find_package
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
          ${CMAKE_CURRENT_SOURCE_DIR}/package/core ${CMAKE_CURRENT_BINARY_DIR}/package-build
          --build-generator ${CMAKE_GENERATOR}
          --build-options -DCMAKE_PREFIX_PATH=${CMAKE_CURRENT_BINARY_DIR}/package-prefix
                          -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${_kpo_consumer_launcher}
          --test-command kpo_consumer)
set_tests_properties(package.find_package PROPERTIES FIXTURES_REQUIRED kpo_installed
                     LABELS package ${_kpo_consumer_env})
# The components (kpo::png, kpo::json, kpo::mujoco when built) and a clear error for one that
# cannot be had; tests/package/*/CMakeLists.txt say what each checks.
if(TARGET kpo_png AND TARGET kpo_json)
  if(TARGET kpo_mujoco)
    set(_kpo_expect_mujoco ON)
  else()
    set(_kpo_expect_mujoco OFF)
  endif()
  add_test(NAME package.components
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
            ${CMAKE_CURRENT_SOURCE_DIR}/package/components
            ${CMAKE_CURRENT_BINARY_DIR}/package-build-components
            --build-generator ${CMAKE_GENERATOR}
            --build-options -DCMAKE_PREFIX_PATH=${CMAKE_CURRENT_BINARY_DIR}/package-prefix
                            -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${_kpo_consumer_launcher}
                            -DKPO_EXPECT_MUJOCO=${_kpo_expect_mujoco}
            --test-command kpo_consumer_components)
  set_tests_properties(package.components PROPERTIES FIXTURES_REQUIRED kpo_installed
                       LABELS package ${_kpo_consumer_env})
endif()
set(_kpo_cases "png|needs PNG, which was not found" "opencv|has no component 'opencv'")
if(NOT TARGET kpo_mujoco)
  list(APPEND _kpo_cases "mujoco|built without the 'mujoco' component")
endif()
foreach(_kpo_case IN LISTS _kpo_cases)
  string(REPLACE "|" ";" _kpo_case "${_kpo_case}")
  list(GET _kpo_case 0 _kpo_ask)
  list(GET _kpo_case 1 _kpo_message)
  string(REPLACE " " "[ \n]+" _kpo_message "${_kpo_message}")  # CMake wraps long messages
  add_test(NAME package.missing_component.${_kpo_ask}
    COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/package/missing
            -B ${CMAKE_CURRENT_BINARY_DIR}/package-build-missing-${_kpo_ask}
            -G ${CMAKE_GENERATOR} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
            -DCMAKE_PREFIX_PATH=${CMAKE_CURRENT_BINARY_DIR}/package-prefix -DKPO_ASK=${_kpo_ask})
  set_tests_properties(package.missing_component.${_kpo_ask} PROPERTIES
                       FIXTURES_REQUIRED kpo_installed LABELS package
                       PASS_REGULAR_EXPRESSION "${_kpo_message}")
endforeach()

# Command-line tests of the kpo tool: tests/cli/*.cmake call
#   kpo_cli_test(NAME <name> EXIT <code> [STDOUT <regex>] [STDERR <regex>] [STDIN <file>]
#                ARGS <arg>...)
# File arguments may use @DATA@ for tests/data.
if(TARGET kpo)
  function(kpo_cli_test)
    cmake_parse_arguments(T "" "NAME;EXIT;STDOUT;STDERR;STDIN" "ARGS" ${ARGN})
    list(TRANSFORM T_ARGS REPLACE "@DATA@" "${CMAKE_CURRENT_SOURCE_DIR}/data")
    string(REPLACE ";" "\\;" _args "${T_ARGS}")
    set(_opt)
    if(DEFINED T_STDOUT)
      list(APPEND _opt "-DSTDOUT=${T_STDOUT}")
    endif()
    if(DEFINED T_STDERR)
      list(APPEND _opt "-DSTDERR=${T_STDERR}")
    endif()
    if(DEFINED T_STDIN)
      string(REPLACE "@DATA@" "${CMAKE_CURRENT_SOURCE_DIR}/data" _stdin "${T_STDIN}")
      list(APPEND _opt "-DSTDIN=${_stdin}")
    endif()
    add_test(NAME cli.${T_NAME}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:kpo> "-DARGS=${_args}" -DEXIT=${T_EXIT}
              ${_opt} -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli.cmake)
    set_tests_properties(cli.${T_NAME} PROPERTIES LABELS cli)
  endfunction()
  file(GLOB _cli_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmake)
  list(FILTER _cli_files EXCLUDE REGEX "run_cli\\.cmake$")
  foreach(f IN LISTS _cli_files)
    include(${f})
  endforeach()
endif()
