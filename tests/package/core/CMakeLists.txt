# A user's project: finds the installed kpo package and links kpo::kpo.
cmake_minimum_required(VERSION 3.25)
project(kpo_consumer LANGUAGES CXX)
find_package(kpo CONFIG REQUIRED)
add_executable(kpo_consumer main.cpp)
target_link_libraries(kpo_consumer PRIVATE kpo::kpo)
