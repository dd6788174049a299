# The synchronisation device's firmware (ATmega328P at 16 MHz), cross-compiled by a custom command
# with avr-gcc (not the host toolchain), and `sync_board`: simavr running that ELF, for the tests
# and for mimic-sync-sim.
set(MIMIC_SYNC_ELF ${CMAKE_BINARY_DIR}/firmware/mimic-sync.elf CACHE INTERNAL "")
set(sync_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/sync.c)
add_custom_command(
  OUTPUT ${MIMIC_SYNC_ELF} ${CMAKE_BINARY_DIR}/firmware/mimic-sync.hex
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/firmware
  COMMAND ${MIMIC_AVR_GCC} -mmcu=atmega328p -DF_CPU=16000000UL -std=gnu11 -Os -g -Wall -Wextra
          -Werror -ffunction-sections -fdata-sections -Wl,--gc-sections
          -o ${MIMIC_SYNC_ELF} ${sync_sources}
  COMMAND ${MIMIC_AVR_OBJCOPY} -O ihex -R .eeprom ${MIMIC_SYNC_ELF}
          ${CMAKE_BINARY_DIR}/firmware/mimic-sync.hex
  DEPENDS ${sync_sources}
  COMMENT "avr-gcc: synchronisation firmware (ATmega328P)"
  VERBATIM)
add_custom_target(sync_firmware ALL DEPENDS ${MIMIC_SYNC_ELF})
install(FILES ${MIMIC_SYNC_ELF} ${CMAKE_BINARY_DIR}/firmware/mimic-sync.hex
        DESTINATION ${MIMIC_SHARE_DIR}/firmware)

if(SIMAVR_FOUND)
  add_library(sync_board STATIC sim/src/avr_board.cpp)
  target_include_directories(sync_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim/include)
  target_link_libraries(sync_board PUBLIC PkgConfig::SIMAVR elf)
  target_compile_definitions(sync_board PUBLIC MIMIC_SYNC_ELF="${MIMIC_SYNC_ELF}")
  add_dependencies(sync_board sync_firmware)
else()
  message(STATUS "simavr (libsimavr-dev) not found: the firmware is built but not simulated")
endif()
