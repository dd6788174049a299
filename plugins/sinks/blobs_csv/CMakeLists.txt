# blobs_csv: the blob table as CSV.
mimic_add_algo_library(blobs_csv_algo SOURCES src/blobs_csv.cpp)
mimic_add_plugin(blobs_csv SOURCES plugin.cpp LIBRARIES blobs_csv_algo)
