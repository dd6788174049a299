mimic_add_plugin(poses_csv SOURCES plugin.cpp)
