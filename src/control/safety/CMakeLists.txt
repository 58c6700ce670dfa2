ius_add_library(ius_safety SOURCES safety_monitor.cpp probe_speed_zone.cpp PUBLIC_LIBS ius_model ius_board Eigen3::Eigen)
ius_rt_hot_path(safety_monitor.cpp)
ius_rt_hot_path(probe_speed_zone.cpp)
