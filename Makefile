# listereo: the README's two commands are `make demo` and `make test`.
# Every target installs missing Debian packages first (scripts/install_deps.sh) and builds
# in the catkin workspace .ws/ (scripts/build.sh).
SHELL := /bin/bash
OUT ?= out/demo

.PHONY: all deps build test demo bench bench-node screenshot clean

all: build

deps:
	scripts/install_deps.sh

build: deps
	scripts/build.sh

# The whole suite (gtest + rostest) through ctest; non-zero exit on any failure.
test: deps
	scripts/run_tests.sh

# The main job: bundled KITTI frames + a synthetic street -> bags -> the nodelet with the shipped
# model -> depth PNGs, PLY clouds, panels and an evaluation against the baselines in $(OUT).
demo: build
	scripts/demo.sh $(OUT)

# Benchmarks (docs/BENCHMARKS.md): every listereo_bench case, then the nodelet against
# stereo_image_proc; `make screenshot` renders docs/rviz_replay.png headless.
bench: build
	scripts/install_deps.sh --bench
	source .ws/devel/setup.bash && rosrun listereo listereo_bench
	scripts/bench_node.sh latency

bench-node: build
	scripts/install_deps.sh --bench
	scripts/bench_node.sh latency
	scripts/bench_node.sh soak

screenshot: build
	scripts/install_deps.sh --bench
	scripts/rviz_screenshot.sh

clean:
	rm -rf .ws
