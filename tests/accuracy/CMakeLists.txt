# mimic-accuracy's figures on pose pairs with known errors (an offset, a rotation, an outlier).
mimic_add_test(accuracy_cli SOURCES test_accuracy_cli.cpp)
add_dependencies(accuracy_cli mimic_accuracy)
target_compile_definitions(accuracy_cli PRIVATE MIMIC_ACCURACY="$<TARGET_FILE:mimic_accuracy>")
