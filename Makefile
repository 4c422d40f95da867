# Quick start: `make demo` and `make test` each do all set-up on a fresh Debian 12 machine.
BUILD_DIR ?= build
JOBS ?= 2
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test bench fuzz asan clean

all: build

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 \
	  || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j$(JOBS)

# Only the command line and the libraries it links: no tests, no benchmarks.
demo: configure
	@cmake --build $(BUILD_DIR) -j$(JOBS) --target plantkit
	@$(BUILD_DIR)/apps/plantkit demo -o out/demo

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j$(JOBS) --timeout 900

bench: build
	@bash scripts/run_benchmarks.sh $(BUILD_DIR)

# Sanitizer build of every test (ASan + UBSan).
asan:
	@$(MAKE) test BUILD_DIR=build-asan CMAKE_FLAGS="-DPLANTKIT_ENABLE_ASAN=ON -DPLANTKIT_ENABLE_UBSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLANTKIT_BUILD_BENCHMARKS=OFF"

# libFuzzer targets for every reader (clang-14), each run for FUZZ_SECONDS.
FUZZ_SECONDS ?= 60
fuzz: deps
	@cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
	  -DPLANTKIT_BUILD_FUZZERS=ON -DPLANTKIT_BUILD_TESTS=ON -DPLANTKIT_BUILD_BENCHMARKS=OFF > build-fuzz.configure.log
	@cmake --build build-fuzz -j$(JOBS) --target fuzzers
	@bash scripts/run_fuzzers.sh build-fuzz $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR) build-asan build-fuzz
