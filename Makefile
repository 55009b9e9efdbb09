# Thin wrapper over CMake. `make run` and `make test` set a fresh Debian 12 machine up by themselves.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: deps configure build run test bench format clean

deps:
	sh scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release -DSTONE_BUILD_LAB=ON

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	./$(BUILD_DIR)/bin/stonelab

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# The benchmark report (not part of `make test`): build/bench/report.md and report.json.
bench: build
	./$(BUILD_DIR)/bin/stonelab-cli bench-suite --out $(BUILD_DIR)/bench

format:
	find app renderer tests -name '*.cpp' -o -name '*.h' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR)
