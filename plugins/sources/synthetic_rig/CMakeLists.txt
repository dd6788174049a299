# synthetic_rig: a virtual sincrovision rig rendering the marker along scripted demonstrations, and
# the single-LED calibration grid capture of a real cell.
mimic_add_algo_library(synthetic_rig_algo SOURCES src/scenario.cpp src/render.cpp)
mimic_add_plugin(synthetic_rig SOURCES plugin.cpp LIBRARIES synthetic_rig_algo)
