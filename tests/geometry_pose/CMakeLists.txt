# Epipolar geometry, triangulation, sphere fit, Kabsch, against closed forms and
# numpy / scipy / cv2 from Debian's python3.
mimic_add_test(geometry_pose SOURCES test_geometry_pose.cpp)
