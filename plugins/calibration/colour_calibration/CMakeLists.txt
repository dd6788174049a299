# colour_calibration: per-camera hue classes from one-colour-at-a-time runs (thesis §5.2.2.1).
mimic_add_algo_library(colour_calibration_algo SOURCES src/colour_calibration.cpp)
mimic_add_plugin(colour_calibration SOURCES plugin.cpp LIBRARIES colour_calibration_algo)
