# led_blobs: LED clusters per camera (thesis §4.3.1.3). The algorithm lives in led_blobs_algo so
# that tests/detection and bench/bench_led_blobs.cpp link it directly.
mimic_add_algo_library(led_blobs_algo SOURCES led_blobs.cpp)
mimic_add_plugin(led_blobs SOURCES plugin.cpp LIBRARIES led_blobs_algo)

# The detection figures of issue 3 on the synthetic rig (prints; see the comment in figures.cpp).
add_executable(led_blobs_figures figures.cpp)
target_link_libraries(led_blobs_figures PRIVATE led_blobs_algo synthetic_rig_algo colour_calibration_algo)
target_include_directories(led_blobs_figures PRIVATE ${CMAKE_SOURCE_DIR}/plugins)
target_compile_definitions(led_blobs_figures PRIVATE MIMIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
