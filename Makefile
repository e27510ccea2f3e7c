# Furrow's front door. Every target first installs missing Debian packages
# (deps/debian-packages.txt), then configures and builds into $(BUILD).
BUILD ?= build
JOBS ?= 2
TYPE ?= Release
FURROW := $(BUILD)/bin/furrow

.PHONY: all deps configure build test demo bench tour clean sanitize fuzz

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@if [ ! -f $(BUILD)/CMakeCache.txt ]; then \
	  gen=""; command -v ninja >/dev/null 2>&1 && gen="-G Ninja"; \
	  cmake -S . -B $(BUILD) $$gen -DCMAKE_BUILD_TYPE=$(TYPE); \
	fi

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900

# The whole method on the embedded data (graphs/demo.yaml), then where to look.
demo: build
	@$(FURROW) run graphs/demo.yaml --out out/demo --jobs $(JOBS)
	@echo ""
	@echo "Look at (in out/demo/):"
	@echo "  renders_reference_expressions_*.png                        the reference given the target's expressions: true, extended, original, registration only (Fig. 5, 6)"
	@echo "  renders_target_coarse.png / renders_target_wrinkled.png   the target's expressions without / with wrinkles (Fig. 11)"
	@echo "  maps_target_wrinkled.png / maps_target_true_wrinkles.png   the transferred wrinkles colour-mapped, against the truth"
	@echo "  maps_target_wrinkled_without_subdivision.png               the same without adaptive subdivision (Fig. 7)"
	@echo "  renders_target_true_wrinkles.png                          the target's own ground-truth wrinkles, to compare with renders_target_wrinkled.png"
	@echo "  renders_reference_wrinkled.png, maps_reference_wrinkled.png the wrinkles synthesized on the reference (a captured subject)"
	@echo "  renders_reference_true_wrinkles.png, maps_reference_true_wrinkles.png: that subject's true wrinkles for the same expressions"
	@echo "  renders_reference_wrinkle_maps.png                        the predicted maps bump-mapped per pixel onto the coarse reference"
	@echo "  video.avi, renders_animation.png                           the animation: coarse | Eq. 14 | Eq. 15 wrinkles (Fig. 9)"
	@echo "  maps_head_wrinkled_three_quarter.png, head_landmarks.png  a whole head (scalp, neck) as the target, its landmarks found"
	@echo "  maps_new_faces_brow_raise.png, maps_age_brow_raise.png     four faces never seen with one brow raise; one of them at 20-80"
	@echo "  maps_region_gains.png                                      the reference's raise: none, forehead x2, forehead 0, glabella 0"
	@echo "  metrics.json                                               the comparisons as numbers (graphs/demo.yaml says which),"
	@echo "                                                             wen_vertex_kept, reference_learned_kept: how much of the true"
	@echo "                                                             wrinkles' depth the learned ones keep (test frames; the reference)"
	@echo "  expressions/, animation/                                   the wrinkled target meshes (OBJ)"
	@echo ""
	@echo "All of it on one page (graph, timeline, metrics, pictures, training curves, 3D viewer):"
	@echo "  $(CURDIR)/out/demo/index.html"

# The engine's tour (vars, include, sweep, foreach, plugins) on noise maps.
tour: build
	@$(FURROW) run graphs/examples/tour.yaml --out out/tour --jobs $(JOBS)

bench: build
	@bench/start_bench.sh $(BUILD)
	@$(BUILD)/bin/furrow-bench-engine
	@$(BUILD)/bin/furrow-bench-learning $(JOBS)
	@bench/vae_vs_pytorch.py $(BUILD)
	@$(BUILD)/bin/furrow-bench-memory
	@$(BUILD)/bin/furrow-bench-geometry
	@$(BUILD)/bin/furrow-bench-pipeline
	@bench/slurm_bench.sh $(BUILD)
	@bench/animate_memory.sh $(BUILD) $(JOBS)

# The whole suite built with AddressSanitizer and UBSan in its own folder
# (build-sanitize), then run. Leak checking is off: libtorch, OpenCV and TBB
# keep allocations to the end of the process by design.
SANITIZE_BUILD ?= build-sanitize
sanitize: deps
	@if [ ! -f $(SANITIZE_BUILD)/CMakeCache.txt ]; then \
	  cmake -S . -B $(SANITIZE_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFURROW_SANITIZE=ON -DFURROW_BUILD_BENCH=OFF; \
	fi
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	@cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) --timeout 2700

# The loaders' libFuzzer targets (OBJ, PLY, npy, capture.yaml, graph YAML),
# each run FUZZ_SECONDS (default 60) from a seed corpus: scripts/fuzz.sh.
fuzz:
	@scripts/install-deps.sh deps/debian-packages.txt deps/debian-packages-fuzz.txt
	@JOBS=$(JOBS) scripts/fuzz.sh

clean:
	rm -rf $(BUILD)
