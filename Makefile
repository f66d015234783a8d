# Convenience entry points; everything real is in CMake. See README.md.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: deps build demo demo-run test validation bench clean sanitize

deps:
	./scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

# A miniature study: a sweep, its analysis, a picture (a few minutes on 2 cores); then the
# analysis of the committed alpha = 4 study, which prints its phi_J table.
demo: build
	./$(BUILD)/shearjam sweep configs/demo-sweep.toml --out demo-study --jobs $(JOBS)
	./$(BUILD)/shearjam analyze demo-study --out demo-study/analysis
	./$(BUILD)/shearjam render "demo-study/phi=0.9000/rate=0.001/seed=1" --forces -o demo-study/analysis/configuration.png
	@echo "demo: state points in demo-study/, tables, fits.json, report.md and fig_*.png in demo-study/analysis/"
	@echo "demo: the committed study studies/alpha4 (real fits; summaries only, a few seconds):"
	./$(BUILD)/shearjam analyze studies/alpha4/runs 'studies/alpha4/runs-[ns]*' --config studies/alpha4/analysis.toml \
	    --out demo-study/alpha4-analysis --no-figures

# One state point with its summary table (~30-60 s).
demo-run: build
	./$(BUILD)/shearjam run configs/demo.toml --out demo-run --force

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE validation

validation: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L validation

sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSHEARJAM_SANITIZE=ON
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS) -LE 'validation|slow'

# The performance table of the README (whole runs, threads, N up to 262144, LAMMPS): 6-13 min (the sizes in one process at the end).
# Kernel micro-benchmarks: ./$(BUILD)/bench/shearjam_bench (Google Benchmark).
bench: build
	./scripts/bench.sh $(BUILD)

clean:
	rm -rf $(BUILD) build-asan
