mimic_add_test(test_rotation SOURCES test_rotation.cpp)
