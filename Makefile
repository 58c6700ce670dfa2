# Thin wrapper over CMake. `make` builds Release -O2 (no -march=native: the binaries deploy).
BUILD_DIR   ?= build
ASAN_DIR    ?= build-asan
BOARD       ?= boards/sim
JOBS        ?= $(shell nproc)
CMAKE_GEN   ?= -G Ninja

.PHONY: all build deps test test-release test-asan bench demo format package clean

all: build

deps:
	tools/install-deps

$(BUILD_DIR)/build.ninja:
	cmake -S . -B $(BUILD_DIR) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=Release

build: $(BUILD_DIR)/build.ninja
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: deps
	$(MAKE) test-release
	$(MAKE) test-asan

test-release: build
	ctest --test-dir $(BUILD_DIR) -j $(JOBS) --output-on-failure

# Sanitizer build: -O1 -g1 (line tables for the reports) keeps its compile time down on 2 cores.
$(ASAN_DIR)/build.ninja:
	cmake -S . -B $(ASAN_DIR) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DIUS_SANITIZE=ON -DIUS_BUILD_TOOLS=OFF \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"

test-asan: $(ASAN_DIR)/build.ninja
	cmake --build $(ASAN_DIR) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --test-dir $(ASAN_DIR) -j $(JOBS) --output-on-failure -LE '^(no_sanitizer|integration)$$'
# The closed-loop integration suites (label `integration`) simulate seconds of MuJoCo plant per
# case; instrumented they take over 400 s, so they run in the Release pass only.

bench: deps build
	$(BUILD_DIR)/tools/bench/ius-bench --board $(BOARD)

demo: deps build
	$(BUILD_DIR)/tools/demo/ius-demo --board $(BOARD)

format:
	find src tests tools -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

package: deps build
	cd $(BUILD_DIR) && cpack -G DEB

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR)
