# aravis_camera (thesis §3.3.4, §5.1): the frame grouping on plain data, and the plugin through its
# .so against Aravis's simulated camera (Fake_1). Built only when Aravis 0.8 is found.
if(NOT TARGET PkgConfig::ARAVIS OR NOT TARGET aravis_camera)
  return()
endif()
mimic_add_test(aravis_tests SOURCES frame_sync_test.cpp aravis_camera_test.cpp
  LIBRARIES aravis_camera_algo PkgConfig::ARAVIS)
add_dependencies(aravis_tests aravis_camera)

# pipelines/track-cameras.yaml end to end, when every stage kind it names is part of the build.
set(_track_stages led_blobs epipolar_matcher marker_pose poses_csv)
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
