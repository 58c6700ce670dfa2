ius_add_test(test_ipc
  SOURCES test_crc32.cpp test_robot_state_channel.cpp test_mesh_channel.cpp test_mesh_swap_policy.cpp
          test_mesh_channel_restart.cpp
  LIBS ius_ipc)
add_subdirectory(openigtlink)
