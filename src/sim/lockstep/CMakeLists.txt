ius_add_library(ius_lockstep SOURCES lockstep_loop.cpp PUBLIC_LIBS ius_plant Eigen3::Eigen)
