# Ultrasound benches (issue 12): the B-mode simulator and the confidence map per frame.
target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/ultrasound_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_ultrasound_sim ius_us_confidence)
# 3D compounding of a tracked sweep into a 0.3 mm grid (issue 12 item 6).
target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/compound_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_us_compounding)
# The raster sweep over the dome scored against the phantom's inclusions (issue 12 item 6).
target_sources(ius-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_bench.cpp)
target_link_libraries(ius-bench PRIVATE ius_ultrasound_sim ius_us_compounding)
