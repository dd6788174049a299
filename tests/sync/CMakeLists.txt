# The synchronisation device: the built firmware in simavr, and the host side.
if(TARGET sync_board)
  mimic_add_test(sync_firmware_sim SOURCES test_firmware.cpp LIBRARIES sync_board sync_serial_algo)
endif()
if(TARGET sync_board)
  mimic_add_test(sync_link_sim SOURCES test_link_sim.cpp LIBRARIES sync_board sync_serial_algo)
endif()
