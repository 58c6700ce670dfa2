# Thin wrapper over CMake. `make` builds Release -O2 (no -march=native: the binaries deploy).
BUILD_DIR   ?= build
ASAN_DIR    ?= build-asan
TSAN_DIR    ?= build-tsan
FUZZ_DIR    ?= build-fuzz
FUZZ_SECONDS ?= 60
BOARD       ?= boards/sim
JOBS        ?= $(shell nproc)
CMAKE_GEN   ?= -G Ninja

.PHONY: all build deps test test-release test-asan test-tsan fuzz bench demo demo-core format package clean

all: build

deps:
	tools/install-deps

$(BUILD_DIR)/build.ninja:
	cmake -S . -B $(BUILD_DIR) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=Release

build: $(BUILD_DIR)/build.ninja
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Release tests, the lockstep safety-limit harness, then the ASan+UBSan and TSan passes.
test: deps
	$(MAKE) test-release
	$(MAKE) harness-lockstep
	$(MAKE) test-asan
	$(MAKE) test-tsan

test-release: build
	ctest --test-dir $(BUILD_DIR) -j $(JOBS) --output-on-failure

# Sanitizer build: -O1 -g1 (line tables for the reports) keeps its compile time down on 2 cores.
$(ASAN_DIR)/build.ninja:
	cmake -S . -B $(ASAN_DIR) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIUS_SANITIZE=ON -DIUS_BUILD_TOOLS=OFF \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"

test-asan: $(ASAN_DIR)/build.ninja
	cmake --build $(ASAN_DIR) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tools/sanitizers/lsan.supp \
	  ctest --test-dir $(ASAN_DIR) -j $(JOBS) --output-on-failure -LE '^(no_sanitizer|integration)$$'
# The closed-loop integration suites (label `integration`) simulate seconds of MuJoCo plant per
# case; instrumented they take over 400 s, so they run in the Release pass only.

# ThreadSanitizer pass over the threaded code only: IPC (seqlock, mesh channel), runtime (SPSC ring,
# logger, cycle trigger, command parser), the command socket and mesh ingest (in-process and in
# ius-control). Only those test folders are configured and only their targets built.
TSAN_TESTS = test_ipc test_runtime test_command_socket test_mesh_distance test_mesh_ingest test_igtl_server \
             test_mesh_ingest_process test_telemetry_writer test_shared_clock_trigger_futex
$(TSAN_DIR)/build.ninja:
	cmake -S . -B $(TSAN_DIR) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIUS_TSAN=ON -DIUS_BUILD_TOOLS=OFF \
	  -DIUS_ONLY_TESTS="ipc;runtime;apps" \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"

test-tsan: $(TSAN_DIR)/build.ninja
	cmake --build $(TSAN_DIR) -j $(JOBS) --target $(TSAN_TESTS)
	@# A test binary that dies before main lists no test case, and ctest then passes without it.
	@for t in $(TSAN_TESTS); do \
	  bin=$$(find $(TSAN_DIR)/tests -name $$t -type f -perm -u+x | head -1); \
	  [ -n "$$($$bin --list-test-names-only 2>/dev/null)" ] || { echo "test-tsan: $$t lists no test case"; exit 1; }; \
	done
	TSAN_OPTIONS=second_deadlock_stack=1:exitcode=66 \
	  ctest --test-dir $(TSAN_DIR) -j $(JOBS) --output-on-failure -LE '^(no_sanitizer|integration|ci)$$'

# libFuzzer targets (tests/fuzz), built with clang in their own dir; each runs FUZZ_SECONDS on its
# corpus (tests/fuzz/corpus/<target>) and prints fuzz_<target>_execs N and fuzz_<target>_crashes N.
$(FUZZ_DIR)/build.ninja:
	CC=clang-14 CXX=clang++-14 cmake -S . -B $(FUZZ_DIR) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DIUS_FUZZ=ON -DIUS_BUILD_TOOLS=OFF -DIUS_ONLY_TESTS=none \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g"

fuzz: deps $(FUZZ_DIR)/build.ninja
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target ius_fuzz_targets
	tools/fuzz/run-fuzzers $(FUZZ_DIR)/tests/fuzz tests/fuzz/corpus $(FUZZ_SECONDS)

# The safety-limit harness (issue 11): the lockstep scenarios, then the process ones; the report
# goes to $(BUILD_DIR)/harness/report.{md,json} and the run ends with harness_scenarios_passed N
# and harness_scenarios_failed N. `harness-lockstep` (CI) leaves out the 30-minute soak and the
# scenarios tagged known_defect (each documents a defect still open).
.PHONY: harness harness-lockstep
harness: deps build
	$(BUILD_DIR)/tools/harness/ius-harness --out $(BUILD_DIR)/harness

harness-lockstep: deps build
	$(BUILD_DIR)/tools/harness/ius-harness --out $(BUILD_DIR)/harness --mode lockstep \
	  --exclude-tag soak --exclude-tag known_defect

bench: deps build
	$(BUILD_DIR)/tools/bench/ius-bench --board $(BOARD)

# The procedure end to end on the simulated board (`ius run`): the run folder goes to
# runs/<date-time>/ and the last lines name the report and print the figures.
demo: deps build
	$(BUILD_DIR)/src/apps/run/ius run --board $(BOARD)

# The control core's closed loop in process and the hold/contact pair as processes (ius-demo).
demo-core: deps build
	$(BUILD_DIR)/tools/demo/ius-demo --board $(BOARD)

format:
	find src tests tools -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

package: deps build
	cd $(BUILD_DIR) && cpack -G DEB

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR)
