# `ius run`: the procedure end to end. It runs the ius-sim, ius-control and ius-perception this
# build makes (installed: the ones beside it; --bin-dir overrides) and the report script.
add_executable(ius main.cpp)
target_link_libraries(ius PRIVATE ius_run_procedure ius_common)
target_compile_definitions(ius PRIVATE
  IUS_RUN_SIM_BIN="$<TARGET_FILE:ius-sim>"
  IUS_RUN_CONTROL_BIN="$<TARGET_FILE:ius-control>"
  IUS_RUN_PERCEPTION_BIN="$<TARGET_FILE:ius-perception>"
  IUS_RUN_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/report/ius-report")
add_dependencies(ius ius-sim ius-control ius-perception)
install(TARGETS ius RUNTIME DESTINATION bin COMPONENT runtime)
