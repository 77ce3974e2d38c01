# Thin entry points (PX4 style). Everything real lives in CMake presets and the scripts they call.
#   make demo   install missing packages, build the simulator (Release), run the default demo
#   make test   install missing packages, build every preset once, run the whole test suite
#   make bench  Release benchmarks, JSON into build/release/bench/
JOBS ?= 2
export CCACHE_BASEDIR := $(CURDIR)
export CCACHE_MAXSIZE ?= 5G
export CCACHE_NOHASHDIR := 1
CTEST_JOBS ?= 2

.PHONY: all deps demo demo-ros test bench bench-report format lint clean dev release clang aarch64 armhf test-dev test-release test-cross check-cross-elves

all: release

# ROS=1 (default): also install Debian's ROS 1 packages for the optional bridge/rosbag replay
# (about 3 min on a fresh machine). `make ROS=0 ...` skips them (ROS targets then skip).
ROS ?= 1
deps:
	@toolchain/install-deps.sh $(if $(filter 1,$(ROS)),--ros)

# ---- builds: one configure + build per preset ----------------------------------------------------
dev release clang aarch64 armhf: deps
	cmake --preset $@ >/dev/null
	cmake --build --preset $@ -j $(JOBS)

# ---- demo ---------------------------------------------------------------------------------------
# Only the simulator: the demo must take under 3 min with the build on a fresh 2-core machine
# (irbl-sim alone builds in about 1.5 min without ccache; the whole release preset takes far longer).
demo:
	@toolchain/install-deps.sh --demo
	cmake --preset release >/dev/null
	cmake --build --preset release -j $(JOBS) --target irbl-sim
	@scripts/demo.sh

# RViz screenshot of a replayed run (ROS 1): build/demo-ros/rviz.png. The release preset ships
# without ROS, so this is the release configuration with the bridge, in its own folder. It needs
# the ROS packages whatever ROS= says: stop before the build, naming the missing ones.
demo-ros: deps
	@toolchain/install-deps.sh --ros --check >/dev/null
	cmake --preset release -B build/release-ros -DIRBL_WITH_ROS=ON -DIRBL_REQUIRE_ROS=ON >/dev/null
	cmake --build build/release-ros -j $(JOBS) --target irbl-sim irbl-ros-bridge
	@scripts/demo-ros.sh build/release-ros

# ---- tests --------------------------------------------------------------------------------------
test-dev: dev
	ctest --preset dev -j $(CTEST_JOBS) -LE "e2e|timing"

test-release: release
	ctest --preset release -j $(CTEST_JOBS) -L "install|e2e|timing"

test-cross: aarch64 armhf
	ctest --preset aarch64 -j $(CTEST_JOBS)
	ctest --preset armhf -j $(CTEST_JOBS)
	@$(MAKE) --no-print-directory check-cross-elves

check-cross-elves:
	@scripts/check-elves.sh build/aarch64/bin "ARM aarch64"
	@scripts/check-elves.sh build/armhf/bin "ARM, EABI5"


# SocketCAN tests on a real kernel in the qemu VM rig (hil/vm/); release binaries.
.PHONY: test-vm
test-vm: release
	@scripts/test-vm.sh build/release
test: test-dev test-release clang test-cross fuzz-smoke test-vm test-deploy
	@echo "make test: dev (ASan+UBSan) + release + clang + aarch64/armhf (qemu) + fuzz smoke + VM + packages all passed"

# ---- Debian packages, their checks, the arm64 SITL run in an emulated board -----------------------
.PHONY: package test-package test-vm-sitl test-deploy
package: deps
	@scripts/package.sh release aarch64 armhf

test-package: package
	@scripts/check-packages.sh build/packages

test-vm-sitl: package
	@scripts/vm-sitl.sh build/packages

test-deploy: test-package test-vm-sitl

# ---- fuzzing: every decoder of outside bytes (tests/fuzz), libFuzzer, clang, build/fuzz -------------
# fuzz-smoke: every target for FUZZ_RUNS executions (about a minute); fuzz: every target for
# FUZZ_SECONDS (FUZZ_JOBS at a time), then the coverage table in build/fuzz/fuzz-report.md.
FUZZ_RUNS ?= 20000
FUZZ_SECONDS ?= 300
FUZZ_JOBS ?= 2
.PHONY: fuzz fuzz-smoke fuzz-build
fuzz-build: deps
	@JOBS=$(JOBS) scripts/fuzz.sh build
fuzz-smoke: fuzz-build
	@FUZZ_RUNS=$(FUZZ_RUNS) FUZZ_JOBS=$(FUZZ_JOBS) scripts/fuzz.sh smoke
fuzz: fuzz-build
	@JOBS=$(JOBS) FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_JOBS=$(FUZZ_JOBS) scripts/fuzz.sh run

# ---- benchmarks ---------------------------------------------------------------------------------
bench: release
	@scripts/bench.sh build/release

# docs/performance.md from the benchmark JSON and three timed simulator runs (N = 10 crossing full
# and half FoV, N = 50 swarm), with the machine, the commit and the date in its header.
bench-report: bench
	@scripts/sim-timing.sh build/release build/release/sim-timing
	@scripts/bench-report.py build/release/bench build/release/sim-timing docs/performance.md

# docs/fault-matrix.md: one lockstep SITL flight per fault, each reaction asserted (release build).
.PHONY: fault-matrix
fault-matrix: release
	@python3 tests/flight/fault_matrix.py build/release/bin/irbl-flight docs/fault-matrix.md --work build/release/fault_matrix

# An hour of SITL missions with the fault matrix cycling (not in make test): SOAK_SECONDS, SOAK_ARGS
# (e.g. --lockstep). Report in build/release/soak/soak-report.md.
SOAK_SECONDS ?= 3600
.PHONY: soak
soak: release
	@python3 scripts/soak.py build/release/bin build/release/soak --seconds $(SOAK_SECONDS) $(SOAK_ARGS)

# docs/config-reference.md from the flight config's key tables (a unit test checks it is current).
.PHONY: config-reference
config-reference: dev
	@cmake --build build/dev --target irbl-flight >/dev/null
	@build/dev/bin/irbl-flight --config-reference > docs/config-reference.md

# ---- style --------------------------------------------------------------------------------------
format:
	@git ls-files '*.hpp' '*.cpp' | xargs clang-format -i

lint: dev
	@scripts/check-history-words.sh
	@git ls-files 'core/*.cpp' 'hal/*.cpp' 'app/*.cpp' | xargs clang-tidy -p build/dev --quiet

clean:
	rm -rf build
