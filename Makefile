# Vantage: the two commands of the quick start are `make demo` and `make test`.
SHELL := /bin/bash
BUILD ?= build
JOBS ?= $(shell nproc)
PACKAGES := $(shell grep -v '^\s*\#' debian-packages.txt | grep -v '^\s*$$')
CMAKE_FLAGS ?=
ifeq ($(CI),true)
  CMAKE_FLAGS += -DVANTAGE_WERROR=ON
endif

.PHONY: deps configure build test demo bench test-sanitize fuzz-build fuzz fuzz-smoke format clean

# Installs only the packages that are missing (idempotent; needs root for apt-get).
deps:
	@missing=$$(for p in $(PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing:" $$missing; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "make deps: all $(words $(PACKAGES)) packages present"; fi

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

# Everything: the vantage binary, the tests, the benchmarks, the examples.
build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The main job: a whole simulated exploration of the bundled default scene.
DEMO_OUT ?= out/demo
DEMO_FLAGS ?= --scene gz_house_1 --views 20 --out $(DEMO_OUT)
# Builds only the vantage binary (make test builds the rest).
demo: configure
	cmake --build $(BUILD) --target vantage -j $(JOBS)
	./$(BUILD)/bin/vantage simulate $(DEMO_FLAGS)
	@echo "make demo: open file://$(abspath $(DEMO_OUT))/report.html in a browser (docs/report.md)"

bench: configure
	cmake --build $(BUILD) --target vantage -j $(JOBS)
	./$(BUILD)/bin/vantage bench

test-sanitize: deps
	cmake --preset sanitize
	cmake --build --preset sanitize -j $(JOBS)
	ctest --preset sanitize -j $(JOBS)

# libFuzzer targets of the parsers (docs/fuzzing.md): clang, ASan + UBSan, only the parsers' files.
FUZZ_BUILD ?= build-fuzz
fuzz-build: deps
	CC=clang-14 CXX=clang++-14 cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Debug -DVANTAGE_FUZZ=ON \
	  -DVANTAGE_BUILD_TESTS=OFF -DVANTAGE_BUILD_BENCHMARKS=OFF -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE \
	  $(CMAKE_FLAGS)
	cmake --build $(FUZZ_BUILD) --target fuzz_all -j $(JOBS)

# Every target for FUZZ_SECONDS each; what they find stays in $(FUZZ_BUILD)/corpus/.
fuzz: FUZZ_SECONDS ?= 60
fuzz: fuzz-build
	tests/fuzz/run_fuzzers.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

fuzz-smoke: FUZZ_SECONDS ?= 10
fuzz-smoke: fuzz-build
	tests/fuzz/run_fuzzers.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

clean:
	rm -rf $(BUILD) build-sanitize $(FUZZ_BUILD)
