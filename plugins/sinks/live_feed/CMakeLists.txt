mimic_add_algo_library(live_feed_algo SOURCES src/live_feed.cpp)
mimic_add_plugin(live_feed SOURCES plugin.cpp LIBRARIES live_feed_algo)
