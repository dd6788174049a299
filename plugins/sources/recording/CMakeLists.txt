# recording: a recorded take (plugins/sinks/recorder, docs/recording.md) fed back through a
# pipeline, from its blobs, its images or its poses.
mimic_add_plugin(recording SOURCES plugin.cpp LIBRARIES recorder_algo)
