# recorder: every take into one SQLite file (docs/recording.md); the take format library is shared
# with the `recording` source and `mimic takes`.
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
mimic_add_algo_library(recorder_algo SOURCES src/take_format.cpp src/take_writer.cpp
  src/take_reader.cpp LIBRARIES SQLite::SQLite3 OpenSSL::Crypto)
mimic_add_plugin(recorder SOURCES plugin.cpp LIBRARIES recorder_algo)
