# Thin wrapper over CMake. `make run` and `make test` set a fresh Debian 12 machine up by themselves.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: deps configure build run test test-sanitize test-fuzz fuzz bench format clean

deps:
	sh scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DSTONE_BUILD_LAB=ON

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	./$(BUILD_DIR)/bin/stonelab

# The whole suite: the Release build's tests (the lab's under Xvfb included), then the same
# renderer and CLI tests under ASan + UBSan, the threaded rendering tests under ThreadSanitizer,
# and every fuzz target for a few seconds over its corpus.
test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)
	$(MAKE) test-sanitize test-fuzz

# The sanitizer and fuzz builds: optimised, with line tables only (-g1), which is all their reports'
# stack traces read (file and line, inlined frames included); full debug information made them
# compile about a quarter slower.
CHECKED = -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"

test-sanitize: deps
	cmake -S . -B build-asan $(CHECKED) -DSTONE_SANITIZE=address -DSTONE_BUILD_LAB=OFF
	cmake --build build-asan -j $(JOBS) --target renderer_tests cli_tests
	ctest --test-dir build-asan --output-on-failure -j $(JOBS)
	cmake -S . -B build-tsan $(CHECKED) -DSTONE_SANITIZE=thread -DSTONE_BUILD_LAB=OFF
	cmake --build build-tsan -j $(JOBS) --target renderer_tests
	ctest --test-dir build-tsan --output-on-failure -j $(JOBS) -R '^(Render|Resolve|ThreadPool)\.'

FUZZ_SECONDS ?= 60
FUZZ_CONFIGURE = CXX=clang++ cmake -S . -B build-fuzz $(CHECKED) -DSTONE_FUZZ=ON -DSTONE_BUILD_LAB=OFF
FUZZ_TARGETS = fuzz_obj fuzz_openmesh fuzz_texture fuzz_scene fuzz_pipeline fuzz_gltf fuzz_lod

test-fuzz: deps
	$(FUZZ_CONFIGURE) -DFUZZ_SECONDS=0
	cmake --build build-fuzz -j $(JOBS) --target $(FUZZ_TARGETS)
	ctest --test-dir build-fuzz --output-on-failure -j $(JOBS)

# Each fuzz target for FUZZ_SECONDS (default 60); crashes land in build-fuzz/tests/fuzz/crashes/.
fuzz: deps
	$(FUZZ_CONFIGURE) -DFUZZ_SECONDS=$(FUZZ_SECONDS)
	cmake --build build-fuzz -j $(JOBS) --target $(FUZZ_TARGETS)
	ctest --test-dir build-fuzz --output-on-failure -j $(JOBS)

# The benchmark report (not part of `make test`): build/bench/report.md and report.json.
# The report, with its OpenGL anchor: on the display there is, else on a private Xvfb.
bench: build
	if [ -n "$${DISPLAY:-}" ]; then ./$(BUILD_DIR)/bin/stonelab-cli bench-suite --out $(BUILD_DIR)/bench; \
	else xvfb-run -a -s "-screen 0 1600x1000x24" ./$(BUILD_DIR)/bin/stonelab-cli bench-suite --out $(BUILD_DIR)/bench; fi

format:
	find app renderer tests -name '*.cpp' -o -name '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan build-fuzz
