# An out-of-tree plugin, as a plugin author writes one: find the installed mimic package, call
# mimic_add_plugin(). Build it with
#   cmake -S plugins/examples/pose_offset -B build-example -DCMAKE_PREFIX_PATH=<mimic prefix>
#   cmake --build build-example
# and run a pipeline with `mimic run FILE --plugin-path build-example` (or MIMIC_PLUGIN_PATH).
cmake_minimum_required(VERSION 3.22)
project(mimic_example_pose_offset LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mimic REQUIRED)
mimic_add_plugin(pose_offset SOURCES pose_offset.cpp ROLE examples)
