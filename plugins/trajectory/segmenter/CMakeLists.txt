mimic_add_algo_library(segmenter_algo SOURCES src/segment.cpp)
mimic_add_plugin(segmenter SOURCES plugin.cpp LIBRARIES segmenter_algo)
