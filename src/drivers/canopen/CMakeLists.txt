ius_add_library(ius_canopen
  SOURCES cia402.cpp sdo.cpp pdo_layout.cpp drive_units.cpp master.cpp bus_schedule.cpp
          board_master_config.cpp board_ports.cpp
  PUBLIC_LIBS ius_can ius_ft ius_board)
