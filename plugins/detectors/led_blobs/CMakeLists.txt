# led_blobs: LED clusters per camera (thesis §4.3.1.3). The algorithm lives in led_blobs_algo so
# that tests/detection and bench/bench_led_blobs.cpp link it directly.
mimic_add_algo_library(led_blobs_algo SOURCES led_blobs.cpp)
mimic_add_plugin(led_blobs SOURCES plugin.cpp LIBRARIES led_blobs_algo)
