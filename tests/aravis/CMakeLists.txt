# aravis_camera (thesis §3.3.4, §5.1): the frame grouping on plain data, and the plugin through its
# .so against Aravis's simulated camera (Fake_1). Built only when Aravis 0.8 is found.
# Without Aravis a placeholder test fails, so that the missing camera tests show in every CTest
# run instead of silently dropping out.
if(NOT TARGET PkgConfig::ARAVIS OR NOT TARGET aravis_camera)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/aravis_not_built.cmake
    "message(FATAL_ERROR \"aravis_camera and its tests were not built: Aravis 0.8 was not found "
    "(install libaravis-dev, see .ci/setup, and configure again)\")\n")
  add_test(NAME AravisCamera.NotBuilt
    COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_BINARY_DIR}/aravis_not_built.cmake)
  return()
endif()
mimic_add_test(aravis_tests SOURCES frame_sync_test.cpp aravis_camera_test.cpp
  LIBRARIES aravis_camera_algo PkgConfig::ARAVIS)
add_dependencies(aravis_tests aravis_camera)

# pipelines/track-cameras.yaml end to end, when every stage kind it names is part of the build.
set(_track_stages led_blobs epipolar_matcher marker_pose poses_csv sync_serial sync_frames
  mimic_sync_sim)
set(_track_ok TRUE)
foreach(t ${_track_stages})
  if(NOT TARGET ${t})
    set(_track_ok FALSE)
  endif()
endforeach()
if(_track_ok)
  mimic_add_test(aravis_pipeline_tests SOURCES pipeline_test.cpp)
  add_dependencies(aravis_pipeline_tests aravis_camera mimic_cli ${_track_stages})
endif()
