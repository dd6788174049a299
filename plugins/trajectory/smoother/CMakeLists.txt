mimic_add_algo_library(smoother_algo SOURCES src/smooth.cpp)
mimic_add_plugin(smoother SOURCES plugin.cpp LIBRARIES smoother_algo)
