# image_files: per-camera image sequences from disk (issue 3 point 4).
mimic_add_algo_library(image_files_algo SOURCES image_io.cpp LIBRARIES ${OpenCV_LIBS})
mimic_add_plugin(image_files SOURCES plugin.cpp LIBRARIES image_files_algo)
