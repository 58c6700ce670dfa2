ius_add_test(test_sim_plant
  SOURCES test_plant_dynamics.cpp test_plant_behaviour.cpp test_friction.cpp test_contact.cpp
  LIBS ius_plant ius_model ius_board
  LABELS sim)
