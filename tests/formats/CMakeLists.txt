# File formats shared by several stages: the calibration grid, atomic text output, text formatting.
mimic_add_test(format_tests SOURCES test_calibration_grid.cpp test_text_format.cpp)
mimic_add_test(json_text_tests SOURCES test_json_text.cpp)
