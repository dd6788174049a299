# File formats shared by several stages: the calibration grid, atomic text output.
mimic_add_test(format_tests SOURCES test_calibration_grid.cpp)
