# grid_calibration: the rig's cameras calibrated in the robot base frame from a single LED
# carried through a grid (thesis §4.2, §5.2.1).
find_package(Ceres REQUIRED)
mimic_add_algo_library(grid_calibration_algo
  SOURCES src/dlt.cpp src/bundle_adjustment.cpp src/evaluation.cpp src/spot.cpp
          src/opencv_peer.cpp src/calibrate.cpp
  LIBRARIES Ceres::ceres ${OpenCV_LIBS})
mimic_add_plugin(grid_calibration SOURCES plugin.cpp LIBRARIES grid_calibration_algo)
