# ius-mesh-load: a lab's own mesh file (PLY, STL, OBJ) onto ius-control's mesh channel.
# Wired from src/apps/CMakeLists.txt with add_subdirectory(mesh_load).
add_executable(ius-mesh-load main.cpp)
target_link_libraries(ius-mesh-load PRIVATE ius_control_app ius_geometry ius_ipc ius_board ius_common)
install(TARGETS ius-mesh-load RUNTIME DESTINATION bin COMPONENT runtime)
