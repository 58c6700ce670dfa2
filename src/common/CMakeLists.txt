# Helpers every process main shares.
find_package(CLI11 REQUIRED)
ius_add_library(ius_common
  SOURCES command_line.cpp board_path.cpp
  PUBLIC_LIBS CLI11::CLI11)
# board_path.cpp tells the build tree from an installed binary and, in the build tree, reads the
# source tree's boards.
target_compile_definitions(ius_common PRIVATE IUS_BUILD_TREE_DIR="${PROJECT_BINARY_DIR}"
                                              IUS_SOURCE_BOARDS_DIR="${IUS_BOARDS_DIR}")
