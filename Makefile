# groundstar: `make demo` and `make test` work on a fresh Debian 12 machine.
BUILD_DIR ?= build
ASAN_DIR ?= build-asan
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build demo test test-asan bench clean format

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The default mission: plan the built-in yard for ugv-small, drive the plan with the physics
# vehicle and judge every climb; then the paper's comparison on paper-s2 and its Table 1.
GS := $(BUILD_DIR)/apps/groundstar
demo: build
	@mkdir -p out
	$(GS) plan yard --vehicle ugv-small --json out/plan.json
	@echo
	$(GS) sim yard --vehicle ugv-small --plan out/plan.json --json out/report.json \
	  --telemetry out/telemetry.csv --replay out/replay.jsonl
	@echo
	$(GS) plan paper-s2 --planner grid --json out/plan-paper-s2-grid.json
	@echo
	$(GS) plan paper-s2 --planner octree --json out/plan-paper-s2-octree.json
	@echo
	$(GS) bench paper --repeat 3 --json out/bench-paper.json

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# ASan + UBSan build of the whole test suite.
test-asan: deps
	cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=Debug -DGROUNDSTAR_SANITIZE=ON $(CMAKE_FLAGS)
	cmake --build $(ASAN_DIR) -j $(JOBS)
	cd $(ASAN_DIR) && UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS)

bench: build
	$(GS) bench paper --repeat 9
	$(GS) bench sim --repeat 5
	$(BUILD_DIR)/bench/groundstar_microbench

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) out
