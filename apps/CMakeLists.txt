add_executable(mimic_cli mimic/main.cpp mimic/takes.cpp)
set_target_properties(mimic_cli PROPERTIES OUTPUT_NAME mimic INSTALL_RPATH "$ORIGIN/../lib")
target_link_libraries(mimic_cli PRIVATE mimic recorder_algo)
install(TARGETS mimic_cli RUNTIME DESTINATION ${MIMIC_BIN_DIR})

# Further tools, one folder each (apps/<tool>/CMakeLists.txt).
file(GLOB MIMIC_APP_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT MIMIC_APP_LISTS)
foreach(list_file ${MIMIC_APP_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  if(NOT dir STREQUAL "${CMAKE_CURRENT_SOURCE_DIR}/mimic")
    add_subdirectory(${dir})
  endif()
endforeach()
