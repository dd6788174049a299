mimic_add_plugin(trajectory_csv SOURCES plugin.cpp)
