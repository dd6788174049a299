# pivot_calibration: the tool tip in the marker frame from poses pivoting about a fixed divot.
mimic_add_algo_library(pivot_calibration_algo SOURCES src/pivot_fit.cpp)
mimic_add_plugin(pivot_calibration SOURCES plugin.cpp LIBRARIES pivot_calibration_algo)
