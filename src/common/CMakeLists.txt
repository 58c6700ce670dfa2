# Helpers every process main shares.
find_package(CLI11 REQUIRED)
ius_add_library(ius_common
  SOURCES command_line.cpp
  PUBLIC_LIBS CLI11::CLI11)
