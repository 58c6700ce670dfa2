# The process mains. Each links the libraries it wires together.
add_executable(ius-control control/main.cpp control/control_loop.cpp control/mesh_ingest.cpp)
target_link_libraries(ius-control PRIVATE ius_runtime ius_ipc ius_board ius_geometry)
install(TARGETS ius-control RUNTIME DESTINATION bin COMPONENT runtime)
