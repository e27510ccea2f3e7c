# Furrow's front door. Every target first installs missing Debian packages
# (deps/debian-packages.txt), then configures and builds into $(BUILD).
BUILD ?= build
JOBS ?= 2
TYPE ?= Release
FURROW := $(BUILD)/bin/furrow

.PHONY: all deps configure build test demo bench tour clean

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

demo: build
	@$(FURROW) run graphs/examples/tour.yaml --out out/tour --jobs $(JOBS)

tour: demo

bench: build
	@$(BUILD)/bin/furrow-bench-engine
	@$(BUILD)/bin/furrow-bench-learning $(JOBS)
	@$(BUILD)/bin/furrow-bench-geometry

clean:
	rm -rf $(BUILD)
