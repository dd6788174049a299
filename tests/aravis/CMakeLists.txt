# aravis_camera (thesis §3.3.4, §5.1): the frame grouping on plain data, and the plugin through its
# .so against Aravis's simulated camera (Fake_1). Built only when Aravis 0.8 is found.
if(NOT TARGET PkgConfig::ARAVIS OR NOT TARGET aravis_camera)
  return()
endif()
mimic_add_test(aravis_tests SOURCES frame_sync_test.cpp aravis_camera_test.cpp
  LIBRARIES aravis_camera_algo PkgConfig::ARAVIS)
add_dependencies(aravis_tests aravis_camera)
