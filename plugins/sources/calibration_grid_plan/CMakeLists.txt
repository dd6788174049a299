# calibration_grid_plan: the robot program that carries the calibration LED through the grid
# (thesis §4.2, §5.2.1), as a motion plan for any writer, and the grid it visits.
mimic_add_algo_library(calibration_grid_plan_algo SOURCES src/grid_plan.cpp)
mimic_add_plugin(calibration_grid_plan SOURCES plugin.cpp LIBRARIES calibration_grid_plan_algo)
