# One folder per plugin, grouped by role: plugins/<role>/<plugin>/CMakeLists.txt, each calling
# mimic_add_plugin(). Adding a folder is all it takes to add a plugin.
file(GLOB MIMIC_PLUGIN_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt)
list(SORT MIMIC_PLUGIN_LISTS)
foreach(list_file ${MIMIC_PLUGIN_LISTS})
  get_filename_component(dir ${list_file} DIRECTORY)
  # examples/ holds out-of-tree plugins (find_package(mimic)); the tests build them that way.
  if(NOT dir MATCHES "/examples/")
    add_subdirectory(${dir})
  endif()
endforeach()

# `mimic_plugins` builds every shipped plugin (what `mimic run` needs besides the command).
get_property(MIMIC_PLUGIN_TARGETS GLOBAL PROPERTY MIMIC_PLUGIN_TARGETS)
add_custom_target(mimic_plugins)
if(MIMIC_PLUGIN_TARGETS)
  add_dependencies(mimic_plugins ${MIMIC_PLUGIN_TARGETS})
endif()
