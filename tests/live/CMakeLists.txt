# The live path over the real GigE Vision protocol: mimic-fake-cameras (Aravis's GigE simulator on
# loopback addresses, started by each test as its own process) -> aravis_camera -> the tracking
# chain. Without Aravis a placeholder test fails, so that the missing tests show in every run.
set(_live_targets aravis_camera mimic_fake_cameras led_blobs epipolar_matcher marker_pose
  poses_csv)
set(_live_ok TRUE)
foreach(t ${_live_targets})
  if(NOT TARGET ${t})
    set(_live_ok FALSE)
  endif()
endforeach()
if(NOT TARGET PkgConfig::ARAVIS OR NOT _live_ok)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/live_not_built.cmake
    "message(FATAL_ERROR \"the live camera tests were not built: Aravis 0.8 or one of "
    "${_live_targets} is missing (install libaravis-dev, see .ci/setup, and configure again)\")\n")
  add_test(NAME LiveCameras.NotBuilt
    COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_BINARY_DIR}/live_not_built.cmake)
  return()
endif()
mimic_add_test(live_tests SOURCES live_pipeline_test.cpp gige_camera_test.cpp
  LIBRARIES fake_cameras_launch fake_cameras_lib ${OpenCV_LIBS})
add_dependencies(live_tests mimic_cli ${_live_targets})
mimic_add_test(fake_camera_args_tests SOURCES test_fake_camera_args.cpp LIBRARIES fake_cameras_lib)
