ius_add_test(test_sim_plant
  SOURCES test_plant_dynamics.cpp test_plant_behaviour.cpp test_friction.cpp test_contact.cpp
          test_lockstep_loop.cpp
  LIBS ius_lockstep ius_plant ius_model ius_board
  LABELS sim)
