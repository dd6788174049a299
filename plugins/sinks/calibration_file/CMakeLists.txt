# calibration_file: writes an estimated rig calibration and its report, atomically.
mimic_add_algo_library(calibration_file_algo SOURCES src/calibration_file.cpp
  LIBRARIES ${OpenCV_LIBS})
mimic_add_plugin(calibration_file SOURCES plugin.cpp LIBRARIES calibration_file_algo)
