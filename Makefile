# Thin entry points (PX4 style). Everything real lives in CMake presets and the scripts they call.
#   make demo   install missing packages, build Release, run the default demo
#   make test   install missing packages, build every preset once, run the whole test suite
#   make bench  Release benchmarks, JSON into build/release/bench/
JOBS ?= 2
export CCACHE_BASEDIR := $(CURDIR)
export CCACHE_MAXSIZE ?= 5G
export CCACHE_NOHASHDIR := 1
CTEST_JOBS ?= 2

.PHONY: all deps demo demo-ros test bench format lint clean dev release clang aarch64 armhf test-dev test-release test-cross check-cross-elves

all: release

# ROS=1 (default): also install Debian's ROS 1 packages for the optional bridge/rosbag replay
# (issue #11; about 3 min on a fresh machine). `make ROS=0 ...` skips them (ROS targets then skip).
ROS ?= 1
deps:
	@toolchain/install-deps.sh $(if $(filter 1,$(ROS)),--ros)

# ---- builds: one configure + build per preset ----------------------------------------------------
dev release clang aarch64 armhf: deps
	cmake --preset $@ >/dev/null
	cmake --build --preset $@ -j $(JOBS)

# ---- demo ---------------------------------------------------------------------------------------
demo: release
	@scripts/demo.sh

# RViz screenshot of a replayed run (ROS 1, issue #11): build/demo-ros/rviz.png
demo-ros: release
	@scripts/demo-ros.sh build/release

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

test: test-dev test-release clang test-cross
	@echo "make test: dev (ASan+UBSan) + release + clang + aarch64/armhf (qemu) all passed"

# ---- benchmarks ---------------------------------------------------------------------------------
bench: release
	@scripts/bench.sh build/release

# ---- style --------------------------------------------------------------------------------------
format:
	@git ls-files '*.hpp' '*.cpp' | xargs clang-format -i

lint: dev
	@git ls-files 'core/*.cpp' 'hal/*.cpp' 'app/*.cpp' | xargs clang-tidy -p build/dev --quiet

clean:
	rm -rf build
