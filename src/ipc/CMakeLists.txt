ius_add_library(ius_ipc
  SOURCES crc32.cpp shared_memory.cpp robot_state_channel.cpp mesh_channel.cpp mesh_swap_policy.cpp
  PUBLIC_LIBS ius_geometry Eigen3::Eigen
  PRIVATE_LIBS rt)
add_subdirectory(openigtlink)
