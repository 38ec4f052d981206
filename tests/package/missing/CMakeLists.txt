# A user's project that requires a component it cannot have: configuring must fail with a message
# that names the component and why (kpo's test checks the message). KPO_ASK is the component list;
# the test hides libpng, so `png` fails for want of its dependency and `opencv` is no component.
cmake_minimum_required(VERSION 3.25)
project(kpo_consumer_missing LANGUAGES CXX)
set(KPO_ASK "png" CACHE STRING "components to require")
set(CMAKE_DISABLE_FIND_PACKAGE_PNG ON)
find_package(kpo CONFIG REQUIRED COMPONENTS ${KPO_ASK})
message(FATAL_ERROR "find_package(kpo COMPONENTS ${KPO_ASK}) succeeded although it cannot")
