add_executable(mimic_cli mimic/main.cpp)
set_target_properties(mimic_cli PROPERTIES OUTPUT_NAME mimic INSTALL_RPATH "$ORIGIN/../lib")
target_link_libraries(mimic_cli PRIVATE mimic)
install(TARGETS mimic_cli RUNTIME DESTINATION ${MIMIC_BIN_DIR})
