# The plugin scanner: a child process that opens and initialises a plugin before mimic does, so
# that a library that crashes takes only the scanner down. It lives beside the plugins folder
# (lib/mimic/), where libmimic looks for it, in the build tree and the installed prefix alike.
add_executable(mimic_plugin_scanner main.cpp)
set_target_properties(mimic_plugin_scanner PROPERTIES OUTPUT_NAME mimic-plugin-scanner
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${MIMIC_LIB_DIR}/mimic
  INSTALL_RPATH "$ORIGIN/..")
target_link_libraries(mimic_plugin_scanner PRIVATE mimic)
install(TARGETS mimic_plugin_scanner RUNTIME DESTINATION ${MIMIC_LIB_DIR}/mimic)
# `mimic` finds the scanner built beside it (libmimic falls back to a plain fork without it).
add_dependencies(mimic_cli mimic_plugin_scanner)
