add_executable(ius-demo demo_main.cpp)
target_link_libraries(ius-demo PRIVATE ius_procedure)
