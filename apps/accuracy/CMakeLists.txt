# mimic-accuracy TRUTH.csv POSES.csv: pose error tables in the form of thesis Tables 5.4-5.6.
add_executable(mimic_accuracy main.cpp)
set_target_properties(mimic_accuracy PROPERTIES OUTPUT_NAME mimic-accuracy INSTALL_RPATH "$ORIGIN/../lib")
target_link_libraries(mimic_accuracy PRIVATE mimic)
install(TARGETS mimic_accuracy RUNTIME DESTINATION ${MIMIC_BIN_DIR})
