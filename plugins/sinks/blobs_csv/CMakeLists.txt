# blobs_csv: the blob table as CSV (issue 3 point 7).
mimic_add_algo_library(blobs_csv_algo SOURCES blobs_csv.cpp)
mimic_add_plugin(blobs_csv SOURCES plugin.cpp LIBRARIES blobs_csv_algo)
