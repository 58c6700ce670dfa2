ius_add_test(test_model
  SOURCES test_model_vs_kdl.cpp test_model_identities.cpp test_model_builder.cpp
          test_model_malformed_urdf.cpp
  LIBS ius_model ius_kdl_reference)
