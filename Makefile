# groundstar: `make demo` and `make test` work on a fresh Debian 12 machine.
BUILD_DIR ?= build
ASAN_DIR ?= build-asan
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 30
# libFuzzer's seed: fixed, so a run that fails in CI fails the same way here; 0 = a new one each run.
FUZZ_SEED ?= 1
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps build demo test docs test-asan test-slurm fuzz bench clean format

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The default mission: plan the built-in yard for ugv-small, drive the plan with the physics
# vehicle and judge every climb; then the paper's comparison on paper-s2, its figures (octree
# leaves, the Octree-A* path), the yard's elevation profile and replay video, and Table 1.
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
	$(GS) render figure paper-s2 --show mesh,octree -o out/figure-octree.png
	$(GS) render figure paper-s2 --plan out/plan-paper-s2-octree.json --show mesh,path,grid --camera top \
	  -o out/figure-path.png
	$(GS) render profile out/plan.json -o out/profile.png
	$(GS) render replay out/replay.jsonl --camera chase -o out/replay.mp4
	@echo
	$(GS) bench paper --repeat 3 --json out/bench-paper.json

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# The API reference of the public headers (docs/Doxyfile) in $(BUILD_DIR)/docs/html; any
# Doxygen warning (a @param naming no parameter, a broken reference) fails it.
docs:
	@bash scripts/install-deps.sh --docs
	@mkdir -p $(BUILD_DIR)/docs
	GS_DOCS_OUT=$(BUILD_DIR)/docs doxygen docs/Doxyfile
	@echo "API reference: $(BUILD_DIR)/docs/html/index.html"

# scripts/slurm on a real, throwaway single-node Slurm (installed by install-deps.sh --slurm):
# a 4-shard sweep as a job array, its merge job, the merge checked against a local run. Where
# Slurm cannot run (not root, no apt, daemons refuse to start) it prints why and passes.
test-slurm: build
	@rcfile=$$(mktemp); log=$$(mktemp); \
	{ bash scripts/slurm/test-local-slurm.sh $(GS); echo $$? >$$rcfile; } 2>&1 | tee $$log; \
	rc=$$(cat $$rcfile); reason=$$(sed -n 's/^SKIP: //p' $$log | tail -n 1); rm -f $$rcfile $$log; \
	if [ "$$rc" = 77 ]; then echo "Slurm test skipped: $$reason"; exit 0; fi; exit $$rc

# ASan + UBSan build of the whole test suite. tests/lsan.supp ignores one leak inside assimp
# (its ASCII STL reader on a truncated file), which the bad-input catalogue triggers.
test-asan: deps
	cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=Debug -DGROUNDSTAR_SANITIZE=ON $(CMAKE_FLAGS)
	cmake --build $(ASAN_DIR) -j $(JOBS)
	cd $(ASAN_DIR) && UBSAN_OPTIONS=print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  ctest --output-on-failure -j $(JOBS)

# libFuzzer (clang) targets in tests/fuzz, each run for FUZZ_SECONDS from its seed corpus
# (tests/fuzz/corpus/<target>; new inputs go to $(FUZZ_DIR)/corpus). A crash, sanitizer
# report, leak, 10 s input or 2 GiB RSS fails the target and leaves the input as
# $(FUZZ_DIR)/<target>-crash-* (full log: $(FUZZ_DIR)/<target>.log), printed in base64 so a
# CI log alone reproduces it; every target runs, then `make fuzz` fails if any did.
FUZZ_TARGETS := fuzz_scene fuzz_mesh fuzz_point_cloud fuzz_octomap fuzz_plan_json fuzz_replay fuzz_sweep fuzz_vehicle \
  fuzz_sweep_cases
fuzz:
	@bash scripts/install-deps.sh --fuzz
	cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DGROUNDSTAR_FUZZ=ON -DGROUNDSTAR_BUILD_TESTS=OFF $(CMAKE_FLAGS)
	cmake --build $(FUZZ_DIR) -j $(JOBS) --target $(FUZZ_TARGETS)
	@failed=""; for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_DIR)/corpus/$$t; \
	  echo "== $$t: $(FUZZ_SECONDS) s, seed $(FUZZ_SEED)"; \
	  if LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp UBSAN_OPTIONS=print_stacktrace=1 \
	    $(FUZZ_DIR)/tests/fuzz/$$t -max_total_time=$(FUZZ_SECONDS) -seed=$(FUZZ_SEED) -timeout=10 \
	    -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_DIR)/$$t- $(FUZZ_DIR)/corpus/$$t \
	    tests/fuzz/corpus/$${t#fuzz_} > $(FUZZ_DIR)/$$t.log 2>&1; then \
	    grep -E '^#[0-9]+.*DONE|stat::number_of_executed_units|stat::average_exec_per_sec' \
	      $(FUZZ_DIR)/$$t.log; \
	  else \
	    grep -v -E '^(-*|Suppressions used:|  count +bytes template| +[0-9]+ +[0-9]+ libassimp.so)$$' \
	      $(FUZZ_DIR)/$$t.log | tail -n 60; failed="$$failed $$t"; \
	    for a in $(FUZZ_DIR)/$$t-*; do [ -f "$$a" ] && echo "input $$a (base64):" && base64 -w 0 "$$a" && echo; done; \
	  fi; \
	done; \
	if [ -n "$$failed" ]; then echo "fuzz: findings in$$failed (see $(FUZZ_DIR)/)"; exit 1; fi

bench: build
	$(GS) bench paper --repeat 9
	$(GS) bench sim --repeat 5
	$(GS) bench render
	$(BUILD_DIR)/bench/groundstar_microbench

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) out
