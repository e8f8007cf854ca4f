# chiaro — the two commands are `make demo` and `make test`; everything else is optional.
# Each target first runs scripts/install-deps.sh (quiet when all is present).

PRESET ?= release
BUILD  := build/$(PRESET)
JOBS   ?= $(shell nproc)
# CI turns warnings into errors.
CMAKE_FLAGS := $(if $(CI),-DCHIARO_WERROR=ON,)

.PHONY: bench-ao all deps configure build demo test bench asan fuzz clean format

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# The demo needs the command-line tool only; `make test` builds the rest.
demo: configure
	@cmake --build $(BUILD) -j $(JOBS) --target chiaro
	@scripts/demo.sh $(BUILD)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: deps
	@cmake --preset release >/dev/null && cmake --build build/release -j $(JOBS) --target chiaro_bench ao_bench env_bench overlay_bench hdr_bench
	@build/release/bench/chiaro_bench --benchmark_counters_tabular=true --benchmark_repetitions=3 \
	  --benchmark_report_aggregates_only=true --benchmark_display_aggregates_only=true
	@build/release/bench/ao_bench --benchmark_counters_tabular=true --benchmark_repetitions=3 \
	  --benchmark_report_aggregates_only=true --benchmark_display_aggregates_only=true
	@build/release/bench/env_bench --benchmark_counters_tabular=true
	@build/release/bench/overlay_bench
	@build/release/bench/hdr_bench --benchmark_counters_tabular=true

bench-ao: deps
	@cmake --preset release >/dev/null && cmake --build build/release -j $(JOBS) --target ao_bench
	@build/release/bench/ao_bench --benchmark_counters_tabular=true --benchmark_repetitions=3 \
	  --benchmark_report_aggregates_only=true --benchmark_display_aggregates_only=true

asan:
	@$(MAKE) --no-print-directory test PRESET=asan

# libFuzzer on every target in fuzz/ for FUZZ_SECONDS each (clang, ASan, UBSan). New inputs
# go to build/fuzz/corpus/<name>; a crash is written to fuzz/crashes/ — make it a corpus
# file under fuzz/corpus/<name>/ once fixed, so that `make test` replays it for ever.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := ply gltf pfm hdr camera_path cli_numbers
fuzz: deps
	@cmake --preset fuzz >/dev/null && cmake --build build/fuzz -j $(JOBS) --target fuzz_targets
	@mkdir -p fuzz/crashes
	@set -e; for t in $(FUZZ_TARGETS); do \
	  mkdir -p build/fuzz/corpus/$$t; echo "fuzz: $$t for $(FUZZ_SECONDS) s"; \
	  build/fuzz/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=4096 \
	    -artifact_prefix=fuzz/crashes/$$t- build/fuzz/corpus/$$t fuzz/corpus/$$t; \
	done

clean:
	rm -rf build out

format: deps
	@git ls-files '*.h' '*.cpp' | xargs clang-format -i
