mimic_add_algo_library(gap_filler_algo SOURCES src/gap_fill.cpp src/glitches.cpp)
mimic_add_plugin(gap_filler SOURCES plugin.cpp LIBRARIES gap_filler_algo)
