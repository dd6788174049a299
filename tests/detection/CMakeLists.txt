# Detection: led_blobs_algo against ground truth and OpenCV, core's hue arithmetic against sampling
# the circle, blobs_csv rows, colour calibration on synthetic samples and on the synthetic rig.
mimic_add_test(test_led_blobs SOURCES test_led_blobs.cpp LIBRARIES led_blobs_algo ${OpenCV_LIBS})
mimic_add_test(test_hue SOURCES test_hue.cpp)
mimic_add_test(test_blobs_csv SOURCES test_blobs_csv.cpp LIBRARIES blobs_csv_algo)
mimic_add_test(test_colour_calibration SOURCES test_colour_calibration.cpp
  LIBRARIES colour_calibration_algo led_blobs_algo synthetic_rig_algo)
# Through the real .so files: they must be built before this test runs.
mimic_add_test(test_detection_plugins SOURCES test_detection_plugins.cpp)
add_dependencies(test_detection_plugins led_blobs blobs_csv colour_calibration)
