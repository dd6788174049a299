# Code that runs on devices of the cell. Built with the AVR toolchain (gcc-avr, avr-libc) whenever
# avr-gcc is found; .ci/setup installs it, so CI always builds and tests the firmware.
find_program(MIMIC_AVR_GCC avr-gcc)
find_program(MIMIC_AVR_OBJCOPY avr-objcopy)
find_program(MIMIC_AVR_SIZE avr-size)
if(PkgConfig_FOUND)
  pkg_check_modules(SIMAVR IMPORTED_TARGET simavr)
endif()
if(MIMIC_AVR_GCC AND MIMIC_AVR_OBJCOPY)
  add_subdirectory(sync)
else()
  message(STATUS "avr-gcc not found: the synchronisation firmware and its tests are not built")
endif()
