mimic_add_plugin(io_csv SOURCES plugin.cpp)
