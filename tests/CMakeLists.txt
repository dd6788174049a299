# Tests: CTest + GoogleTest. Each area has a folder tests/<area>/ with its own CMakeLists.txt that
# calls mimic_add_test(); a folder is picked up by being there.
find_package(GTest REQUIRED)
include(GoogleTest)

# Debian's python3 (numpy, scipy, opencv from apt) for independent references in test scripts.
set(MIMIC_REFERENCE_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with numpy/scipy/cv2")

# mimic_add_test(<name> SOURCES <files>... [LIBRARIES <targets>...])
function(mimic_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mimic GTest::gtest GTest::gtest_main ${ARG_LIBRARIES})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    MIMIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MIMIC_BINARY_DIR="${CMAKE_BINARY_DIR}"
    MIMIC_CLI="$<TARGET_FILE:mimic_cli>"
    MIMIC_REFERENCE_PYTHON="${MIMIC_REFERENCE_PYTHON}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# mimic_require_targets(<ok_var> <placeholder_test> <what> TARGETS <target>... [HINT <text>])
# Sets <ok_var> to TRUE when every target is part of the build. Otherwise it adds a test
# <placeholder_test> that fails naming the missing targets, so that tests which could not be built
# show in every CTest run instead of silently dropping out.
function(mimic_require_targets ok_var test_name what)
  cmake_parse_arguments(ARG "" "HINT" "TARGETS" ${ARGN})
  set(missing)
  foreach(t ${ARG_TARGETS})
    if(NOT TARGET ${t})
      list(APPEND missing ${t})
    endif()
  endforeach()
  if(NOT missing)
    set(${ok_var} TRUE PARENT_SCOPE)
    return()
  endif()
  list(JOIN missing ", " missing_text)
  string(MAKE_C_IDENTIFIER "${test_name}" script)
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${script}.cmake)
  file(WRITE ${script}
    "message(FATAL_ERROR \"${what} were not built: missing ${missing_text} ${ARG_HINT}\")\n")
  add_test(NAME ${test_name} COMMAND ${CMAKE_COMMAND} -P ${script})
  set(${ok_var} FALSE PARENT_SCOPE)
endfunction()

mimic_add_subdirectories("*")
