# Regression tests of the libFuzzer findings (tests/fuzz/regressions/<target>/): the crashing
# inputs through the same entry points, with gcc in the normal and the ASan+UBSan builds.
ius_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp
             LIBS ius_can ius_geometry ius_model ius_board)
