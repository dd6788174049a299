mimic_add_plugin(pose_csv SOURCES plugin.cpp)
