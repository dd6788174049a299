# The main job end to end: pipelines/demo.yaml through the mimic command, checked against the
# synthetic rig's ground truth and read back with the writers' readers.
mimic_add_test(demo_tests SOURCES test_demo.cpp LIBRARIES synthetic_rig_algo)
add_dependencies(demo_tests mimic_cli mimic_plugins)
