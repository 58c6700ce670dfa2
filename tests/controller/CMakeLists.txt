add_library(ius_controller_test_surfaces STATIC analytic_surfaces.cpp)
target_include_directories(ius_controller_test_surfaces PUBLIC ${PROJECT_SOURCE_DIR}/tests
                                                               ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ius_controller_test_surfaces PUBLIC Eigen3::Eigen)

ius_add_test(controller_tests
  SOURCES
    surface_coordinates_test.cpp
    impedance_damping_test.cpp
    task_impedance_test.cpp
    controller_test.cpp
    setpoint_generator_test.cpp
  LIBS ius_controller ius_controller_test_surfaces ius_model ius_board)
