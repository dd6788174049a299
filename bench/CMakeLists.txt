# Benchmarks (Google Benchmark): one bench_<topic>.cpp each; speed is reported as ratios against
# a baseline measured in the same run, never asserted in tests.
get_property(MIMIC_ALGO_LIBRARIES GLOBAL PROPERTY MIMIC_ALGO_LIBRARIES)
file(GLOB MIMIC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${MIMIC_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mimic benchmark::benchmark ${OpenCV_LIBS} yaml-cpp
    ${MIMIC_ALGO_LIBRARIES})
  target_compile_definitions(${name} PRIVATE MIMIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
# Ceres, for bench_pose's comparison of the pose refinement with a general solver.
find_package(Ceres QUIET)
if(Ceres_FOUND)
  target_link_libraries(bench_pose PRIVATE Ceres::ceres)
  target_compile_definitions(bench_pose PRIVATE MIMIC_HAVE_CERES=1)
endif()
