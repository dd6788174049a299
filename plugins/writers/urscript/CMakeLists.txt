mimic_add_algo_library(urscript_algo SOURCES src/urscript.cpp)
mimic_add_plugin(urscript SOURCES plugin.cpp LIBRARIES urscript_algo)
