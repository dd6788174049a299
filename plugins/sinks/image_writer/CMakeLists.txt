# image_writer: writes every camera's frames as a PNG sequence.
mimic_add_algo_library(image_writer_algo SOURCES src/png_writer.cpp LIBRARIES ${OpenCV_LIBS})
mimic_add_plugin(image_writer SOURCES plugin.cpp LIBRARIES image_writer_algo)
