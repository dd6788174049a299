# mqtt_poses: the live pose stream over MQTT (Debian's libmosquitto-dev, pkg-config libmosquitto).
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
mimic_add_algo_library(mqtt_poses_algo SOURCES src/pose_json.cpp src/mqtt_link.cpp
  LIBRARIES PkgConfig::MOSQUITTO)
mimic_add_plugin(mqtt_poses SOURCES plugin.cpp LIBRARIES mqtt_poses_algo)
