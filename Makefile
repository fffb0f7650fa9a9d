# edgeloc: the commands a user runs. `make test` and `make demo` install and build first.
BUILD ?= build
JOBS ?= $(shell nproc)
ARGS ?=
CMAKE_FLAGS = -DCATKIN_ENABLE_TESTING=ON -DCMAKE_BUILD_TYPE=Release \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3
# Ninja (Debian's ninja-build, from make deps) where it is there: it compiles a target's files
# while the libraries it links are still being built, which make's per-target order does not
# (make test's time, issue 14, docs/benchmarks.md). A build directory keeps the generator it was
# configured with; every command here builds through `cmake --build`, which works with either.
# GENERATOR=... picks one; empty: Ninja if make deps (which runs first) left it installed.
GENERATOR ?=

.PHONY: deps configure build test demo bench format format-check clean evo

deps:
	scripts/install_deps.sh

$(BUILD)/CMakeCache.txt:
	g="$(GENERATOR)"; [ -n "$$g" ] || { command -v ninja >/dev/null && g=Ninja || g="Unix Makefiles"; }; \
	cmake -S . -B $(BUILD) -G "$$g" $(CMAKE_FLAGS)

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# run_tests.sh builds everything and the tests in one build run, so that the test bags render
# while the test programs compile.
test: configure format-check
	BUILD=$(BUILD) JOBS=$(JOBS) scripts/run_tests.sh

demo: build
	BUILD=$(BUILD) scripts/demo.sh $(ARGS)

bench: build
	BUILD=$(BUILD) scripts/bench.sh $(ARGS)

# evo (PyPI) in its own virtual environment, for docs/trajectories.md's evo commands.
evo: deps
	EVO_VENV=$(BUILD)/evo-venv scripts/install_evo.sh

format:
	scripts/format.sh --fix

format-check:
	scripts/format.sh --check

clean:
	rm -rf $(BUILD) demo_output

# ---------------------------------------------------------------------------------------------
# Hardening (issue 13): sanitizers and fuzzers, each in its own build directory (docs/hardening.md).
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
BAGS_FROM ?=

.PHONY: test-sanitize fuzz soak

test-sanitize: deps
	BUILD=$(ASAN_BUILD) JOBS=$(JOBS) BAGS_FROM=$(BAGS_FROM) scripts/test_sanitize.sh

fuzz: deps
	BUILD=$(FUZZ_BUILD) JOBS=$(JOBS) FUZZ_SECONDS=$(FUZZ_SECONDS) scripts/fuzz.sh $(ARGS)

# The 30-minute soak (issue 13, not part of make test): a looped bag through the nodelet stack,
# resident memory, threads and fds of the manager recorded (scripts/soak.sh; SOAK_MINUTES=...).
soak: build
	cmake --build $(BUILD) -j$(JOBS) --target edgeloc_bag_mmw4f_short
	BUILD=$(BUILD) scripts/soak.sh $(ARGS)
