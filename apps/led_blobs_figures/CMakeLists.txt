# led_blobs_figures: the detection figures on the synthetic rig (prints; see main.cpp). Not
# installed: a measuring tool for developers.
add_executable(led_blobs_figures main.cpp)
target_link_libraries(led_blobs_figures PRIVATE led_blobs_algo synthetic_rig_algo
  colour_calibration_algo)
target_compile_definitions(led_blobs_figures PRIVATE MIMIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
