# led_blobs: LED clusters per camera (thesis §4.3.1.3). The algorithm is led_blobs_algo, with its
# public header <mimic/led_blobs/led_blobs.hpp>.
mimic_add_algo_library(led_blobs_algo SOURCES src/led_blobs.cpp)
mimic_add_plugin(led_blobs SOURCES plugin.cpp LIBRARIES led_blobs_algo)
