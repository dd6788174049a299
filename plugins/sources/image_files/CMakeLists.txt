# image_files: per-camera image sequences from disk; the files say what they hold.
mimic_add_algo_library(image_files_algo SOURCES src/image_io.cpp src/image_header.cpp LIBRARIES ${OpenCV_LIBS})
mimic_add_plugin(image_files SOURCES plugin.cpp LIBRARIES image_files_algo)
