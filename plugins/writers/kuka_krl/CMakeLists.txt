mimic_add_algo_library(kuka_krl_algo SOURCES src/kuka_krl.cpp)
mimic_add_plugin(kuka_krl SOURCES plugin.cpp LIBRARIES kuka_krl_algo)
