# Google Benchmark programs benchmarks/bench_<topic>.cpp (globbed). Peers (OpenCV, orocos-KDL,
# Regina) are optional: each benchmark compiles its peer column only when the peer is found.
find_package(benchmark REQUIRED)
# OpenCV: targets opencv_core, opencv_imgproc and (contrib) opencv_ximgproc, KPO_OPENCV_FOUND;
# also works on machines with only OpenCV's per-module -dev packages (no OpenCVConfig.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/kpoOpenCV.cmake)
find_package(orocos_kdl QUIET)
# Regina (Debian regina-normal-dev): headers in <prefix>/include/regina-normal, the engine in
# libregina-engine, which needs GMP's C and C++ libraries on the link line.
find_path(KPO_REGINA_INCLUDE regina-core.h PATH_SUFFIXES regina-normal)
find_library(KPO_REGINA_LIB regina-engine)
find_library(KPO_GMP_LIB gmp)
find_library(KPO_GMPXX_LIB gmpxx)

file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
if(NOT TARGET kpo::mujoco)
  list(FILTER _benches EXCLUDE REGEX "bench_(mujoco|closed_loop)\\.cpp$")  # the MuJoCo world needs MuJoCo
endif()
foreach(src IN LISTS _benches)
  get_filename_component(_name ${src} NAME_WE)
  add_executable(${_name} ${src})
  target_link_libraries(${_name} PRIVATE kpo::kpo kpo_dev_flags benchmark::benchmark)
  if(TARGET kpo::png)
    target_link_libraries(${_name} PRIVATE kpo::png)
  endif()
endforeach()

if(TARGET bench_mujoco)
  target_link_libraries(bench_mujoco PRIVATE kpo::mujoco)
endif()
if(TARGET bench_closed_loop)  # a success-rate program with its own main (docs/closed-loop.md)
  target_link_libraries(bench_closed_loop PRIVATE kpo::mujoco)
endif()

# bench_ik: orocos-KDL's NR_JL and LMA solvers as peers of the closed-form PA10 IK.
if(TARGET bench_ik AND orocos_kdl_FOUND)
  target_include_directories(bench_ik SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(bench_ik PRIVATE ${orocos_kdl_LIBRARIES})
  target_compile_definitions(bench_ik PRIVATE KPO_HAVE_KDL)
endif()

# bench_jones: Regina's Link::jones() as the peer of kpo's Jones polynomial.
if(TARGET bench_jones AND KPO_REGINA_INCLUDE AND KPO_REGINA_LIB AND KPO_GMP_LIB AND KPO_GMPXX_LIB)
  target_include_directories(bench_jones SYSTEM PRIVATE ${KPO_REGINA_INCLUDE})
  target_link_libraries(bench_jones PRIVATE ${KPO_REGINA_LIB} ${KPO_GMPXX_LIB} ${KPO_GMP_LIB})
  target_compile_definitions(bench_jones PRIVATE KPO_HAVE_REGINA)
endif()

# bench_vision: OpenCV's cv::ximgproc::thinning (Zhang–Suen, Guo–Hall) as the peers of
# kpo's Hilditch thinning, on the same masks.
if(TARGET bench_vision AND TARGET opencv_ximgproc)
  target_link_libraries(bench_vision PRIVATE opencv_ximgproc)
  target_compile_definitions(bench_vision PRIVATE KPO_HAVE_OPENCV)
endif()
