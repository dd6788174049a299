# grid_calibration: the rig's cameras calibrated in the robot base frame from a single LED
# carried through a grid (thesis §4.2, §5.2.1).
find_package(Ceres REQUIRED)
mimic_add_algo_library(grid_calibration_algo
  SOURCES src/dlt.cpp src/bundle_adjustment.cpp src/evaluation.cpp src/spot.cpp
          src/opencv_peer.cpp src/calibrate.cpp
  LIBRARIES Ceres::ceres ${OpenCV_LIBS})
mimic_add_plugin(grid_calibration SOURCES plugin.cpp LIBRARIES grid_calibration_algo)

# The calibration figures on a rendered capture (prints; see the comment in figures.cpp).
add_executable(grid_calibration_figures figures.cpp)
target_link_libraries(grid_calibration_figures PRIVATE grid_calibration_algo image_files_algo)
