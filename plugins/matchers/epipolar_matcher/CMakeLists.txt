# epipolar_matcher: 3D LED candidates from the blobs of every camera pair (thesis §4.3.1.4).
mimic_add_algo_library(epipolar_matcher_algo SOURCES src/epipolar_matching.cpp)
mimic_add_plugin(epipolar_matcher SOURCES plugin.cpp LIBRARIES epipolar_matcher_algo)
