# Convenience entry points; everything real is in CMake. See README.md.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: deps build demo test validation bench clean sanitize

deps:
	./scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/shearjam run configs/demo.toml --out demo-run --force

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE validation

validation: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L validation

sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSHEARJAM_SANITIZE=ON
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS) -LE 'validation|slow'

bench: build
	./$(BUILD)/bench/shearjam_bench

clean:
	rm -rf $(BUILD) build-asan
