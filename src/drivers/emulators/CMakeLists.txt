ius_add_library(ius_device_emulators
  SOURCES cia402_drive_emulator.cpp ati_ft_emulator.cpp
  PUBLIC_LIBS ius_canopen ius_ft ius_can)
