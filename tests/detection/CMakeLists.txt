# Detection (issue 3, points 5-7): led_blobs_algo against ground truth and OpenCV, the plugins
# through their .so (StageHarness), colour calibration.
mimic_add_test(test_led_blobs SOURCES test_led_blobs.cpp LIBRARIES led_blobs_algo ${OpenCV_LIBS})
