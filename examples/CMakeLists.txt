# Numbered example programs (examples/NN_<topic>.cpp, globbed) run as tests so they cannot
# rot; the kpo command-line tool is built from examples/kpo/.
find_package(PNG REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

file(GLOB _examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(src IN LISTS _examples)
  get_filename_component(_name ${src} NAME_WE)
  if(_name STREQUAL "50_pa10_pipeline" AND NOT TARGET kpo::mujoco)
    continue()  # the closed loop in the MuJoCo world (docs/execution.md)
  endif()
  add_executable(example_${_name} ${src})
  target_link_libraries(example_${_name} PRIVATE kpo::kpo kpo::png kpo::json kpo_dev_flags)
  if(_name STREQUAL "50_pa10_pipeline")
    target_link_libraries(example_${_name} PRIVATE kpo::mujoco)
  endif()
  if(KPO_BUILD_TESTS)
    add_test(NAME example.${_name} COMMAND example_${_name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(example.${_name} PROPERTIES LABELS example)
  endif()
endforeach()

file(GLOB _tool_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kpo/*.cpp)
add_executable(kpo ${_tool_srcs})
target_link_libraries(kpo PRIVATE kpo::kpo kpo::png kpo::json kpo_dev_flags)
target_include_directories(kpo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/kpo)
install(TARGETS kpo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
