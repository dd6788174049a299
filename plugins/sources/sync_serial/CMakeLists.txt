mimic_add_algo_library(sync_serial_algo SOURCES src/protocol.cpp src/link.cpp)
