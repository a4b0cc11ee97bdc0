# Thin front over CMake. `make run` and `make test` do all the set-up themselves.
BUILD ?= build
JOBS  ?= 2
# The nested makes of the CMake build print no "Entering directory" line per target.
MAKEFLAGS += --no-print-directory
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: deps configure build run test test-slurm bench clean

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job: solve the built-in default scenario in FD and HD, write plans and a picture to out/.
# It needs the command-line tool only, so only the library and the tool are built (not the tests,
# benchmarks, examples and the Python module: `make build` or `make test` builds those).
run: configure
	cmake --build $(BUILD) -j $(JOBS) --target uavrelay_cli
	bash scripts/run-default.sh $(BUILD)/uavrelay out

# The tests also drive the mission page in headless Chromium (installed here, not for `run`).
test: build
	bash scripts/install-deps.sh --browser
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# A real one-node Slurm cluster on localhost runs docs/slurm-array.sbatch (installs slurm-wlm
# and munge; needs root). Not part of `make test`: docs/EXPERIMENTS.md.
test-slurm: build
	bash scripts/test-slurm.sh $(BUILD)

bench: build
	bash scripts/bench.sh $(BUILD)

clean:
	rm -rf $(BUILD) out
