# ctamp: the two commands of the README.
#   make demo   set-up (Debian packages), Release build, the main demo
#   make test   set-up, build, every test (ctest)
# and the reliability checks (docs/RELIABILITY.md):
#   make test-sanitize   every test again, built with ASan + UBSan (in build-asan/)
#   make fuzz            the libFuzzer targets of fuzz/, FUZZ_SECONDS each (clang, in build-fuzz/)
#   make test-cluster    a single-node Slurm cluster on this machine: a sharded campaign and map
#                        build merged and compared with unsharded runs (docs/cluster.md)
# and for developers:
#   make format          reformat the C++ sources (.clang-format; `make test` checks them)
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
SANITIZE_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS = sequence scene robot_profile kinmap pddl mesh goal

# A sanitizer report ends the process that made it with exit code 86 (never mistaken for
# ctamp's exit codes 0-3). ASan and LSan reports are also written under
# $(SANITIZE_BUILD)/sanitizer-logs, which test-sanitize demands empty at the end, so that a
# report in a process whose exit code a shell test ignores still fails the pass (gcc's UBSan
# runtime ignores log_path next to ASan: its reports go to stderr, with the same exit code).
# Suppressions: tests/sanitizers/ (third-party code only).
SANITIZER_LOGS = $(abspath $(SANITIZE_BUILD))/sanitizer-logs
SANITIZER_SUPP = $(abspath tests/sanitizers)
SANITIZER_COMMON = halt_on_error=1:exitcode=86:print_stacktrace=1:log_path=$(SANITIZER_LOGS)/report
export_sanitizer_env = \
  export ASAN_OPTIONS=$(SANITIZER_COMMON):detect_leaks=1:strict_init_order=1:suppressions=$(SANITIZER_SUPP)/asan.supp \
         UBSAN_OPTIONS=$(SANITIZER_COMMON):suppressions=$(SANITIZER_SUPP)/ubsan.supp \
         LSAN_OPTIONS=suppressions=$(SANITIZER_SUPP)/lsan.supp:print_suppressions=0

.PHONY: all setup configure build demo test bench clean test-sanitize fuzz format test-cluster

all: build

setup:
	@scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/ctamp demo

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	@for b in $(BUILD)/bench/*_benchmark; do echo "== $$b"; $$b; done

test-sanitize: setup
	@cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCTAMP_SANITIZE=ON \
	  -DCTAMP_BUILD_BENCHMARKS=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	@rm -rf $(SANITIZER_LOGS) && mkdir -p $(SANITIZER_LOGS)
	@$(export_sanitizer_env); ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS)
	@if [ -n "$$(ls -A $(SANITIZER_LOGS))" ]; then \
	  cat $(SANITIZER_LOGS)/*; echo "test-sanitize: sanitizer reports in $(SANITIZER_LOGS)"; exit 1; \
	fi; echo "test-sanitize: no sanitizer report"

fuzz:
	@scripts/setup.sh fuzz
	@cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCTAMP_FUZZ=ON -DCTAMP_BUILD_TESTS=OFF -DCTAMP_BUILD_BENCHMARKS=OFF >/dev/null
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target $(FUZZ_TARGETS:%=%_fuzzer)
	@fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

test-cluster: build
	@scripts/setup.sh cluster
	@tests/cluster/test_cluster.sh $(BUILD)

format:
	@scripts/format.sh

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD) $(FUZZ_BUILD)
