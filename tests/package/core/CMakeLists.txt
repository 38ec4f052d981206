# A user's project that links kpo::kpo alone: it must need Eigen and nothing else, so libpng and
# nlohmann_json are hidden from find_package here (as on a machine without them). A config that
# looked for them unasked would fail to configure.
cmake_minimum_required(VERSION 3.25)
project(kpo_consumer LANGUAGES CXX)
set(CMAKE_DISABLE_FIND_PACKAGE_PNG ON)
set(CMAKE_DISABLE_FIND_PACKAGE_nlohmann_json ON)
set(CMAKE_DISABLE_FIND_PACKAGE_mujoco ON)
find_package(kpo CONFIG REQUIRED)
foreach(t IN ITEMS kpo::png kpo::json kpo::mujoco)
  if(TARGET ${t})
    message(FATAL_ERROR "${t} is defined although no component was asked for")
  endif()
endforeach()
add_executable(kpo_consumer main.cpp)
target_link_libraries(kpo_consumer PRIVATE kpo::kpo)
