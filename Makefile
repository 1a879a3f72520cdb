# listereo: `make demo` (the README's "Quick start") and `make test` (docs/development.md, "Tests and CI").
# Every target installs missing Debian packages first (scripts/install_deps.sh) and builds
# in the catkin workspace .ws/ (scripts/build.sh).
SHELL := /bin/bash
OUT ?= out/demo

.PHONY: all deps build test sanitize demo bench bench-node screenshot ablation clean

all: build

deps:
	scripts/install_deps.sh

build: deps
	scripts/build.sh

# The whole suite (gtest + rostest) through ctest; non-zero exit on any failure.
test: deps
	scripts/run_tests.sh

# The message fuzz test once under AddressSanitizer + UBSan, in its own workspace .ws_asan/
# (scripts/sanitize_fuzz.sh; not part of `make test`: the instrumented build takes minutes).
sanitize: deps
	scripts/sanitize_fuzz.sh

# The main job: bundled KITTI frames + a synthetic street -> bags -> the nodelet with the shipped
# model -> depth PNGs, PLY clouds, panels and an evaluation against the baselines in $(OUT).
demo: build
	scripts/demo.sh $(OUT)

# Benchmarks (docs/BENCHMARKS.md): every listereo_bench case, then the nodelet against
# stereo_image_proc; `make screenshot` renders docs/rviz_replay.png and docs/rviz_side.png headless.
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
	scripts/rviz_screenshot.sh "" docs/rviz_side.png side

# The beta 0.5 vs beta 0 ablation (docs/experiments.md, "Training ablations"): two 60-minute
# self-supervised runs of the lite network without its fill fusion, side by side, scored on held-out
# synthetic streets (scripts/train_ablation.sh; BUDGET=seconds per run; LIDAR=vlp16 for a 16-beam
# sensor, in out/ablation_vlp16).
BUDGET ?= 3600
LIDAR ?= hdl64
ABLATION_OUT = out/ablation$(if $(filter-out hdl64,$(LIDAR)),_$(LIDAR))
ablation: build
	LIDAR=$(LIDAR) scripts/train_ablation.sh $(ABLATION_OUT) $(BUDGET)

clean:
	rm -rf .ws .ws_asan
