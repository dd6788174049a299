# synthetic_rig: a virtual sincrovision rig rendering the marker along scripted demonstrations
# (issue 3 point 3).
mimic_add_algo_library(synthetic_rig_algo SOURCES scenario.cpp render.cpp)
mimic_add_plugin(synthetic_rig SOURCES plugin.cpp LIBRARIES synthetic_rig_algo)
