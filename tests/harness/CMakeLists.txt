if(TARGET ius_harness)
  # The harness's own parts: the scenario loader's refusals, board variants, the report.
  ius_add_test(test_harness_parts
    SOURCES test_scenario_loader.cpp test_board_variant.cpp test_report.cpp
    LIBS ius_harness ius_board)
  # The scenarios tagged `smoke` (tests/scenarios), in lockstep: the default `make test` runs the
  # harness itself (about 10 s).
  ius_add_test(test_harness_smoke
    SOURCES test_harness_smoke.cpp
    LIBS ius_harness
    LABELS integration harness)
endif()
