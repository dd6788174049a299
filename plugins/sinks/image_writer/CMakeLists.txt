# image_writer: writes every camera's frames as a PNG sequence (issue 3 point 4).
mimic_add_algo_library(image_writer_algo SOURCES png_writer.cpp LIBRARIES ${OpenCV_LIBS})
mimic_add_plugin(image_writer SOURCES plugin.cpp LIBRARIES image_writer_algo)
