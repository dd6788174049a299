# The source tree's own layout: apps, plugins and tests are each a folder of folders, and a folder
# with a CMakeLists.txt is built by being there.

# mimic_add_subdirectories(<glob> [EXCLUDE <regex>]): add_subdirectory() for every folder below
# the current one that matches <glob> ("*", "*/*") and holds a CMakeLists.txt, in sorted order,
# except those whose path matches <regex>.
function(mimic_add_subdirectories glob)
  cmake_parse_arguments(ARG "" "EXCLUDE" "" ${ARGN})
  file(GLOB lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${glob}/CMakeLists.txt)
  list(SORT lists)
  foreach(list_file ${lists})
    get_filename_component(dir ${list_file} DIRECTORY)
    if(ARG_EXCLUDE AND dir MATCHES "${ARG_EXCLUDE}")
      continue()
    endif()
    add_subdirectory(${dir})
  endforeach()
endfunction()
