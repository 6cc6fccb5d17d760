# The two commands a user types: `make reproduce` and `make test`.
# Both install missing Debian packages, configure and build first: `reproduce` only what
# building and running the program needs, `test` also the test tools.
MAKEFLAGS += --no-print-directory
PRESET ?= ci
BUILD  := build/$(PRESET)
# The tests run in a build under the address and undefined-behaviour sanitizers.
TEST_PRESET ?= asan
OUT    ?= results
PREFIX ?= /usr/local

# The program alone, or everything.
PROGRAM_ONLY := -DAIRSUSP_BUILD_TESTS=OFF -DAIRSUSP_BUILD_BENCH=OFF -DAIRSUSP_BUILD_PYTHON=OFF
EVERYTHING   := -DAIRSUSP_BUILD_TESTS=ON -DAIRSUSP_BUILD_BENCH=ON -DAIRSUSP_BUILD_PYTHON=ON

.PHONY: all deps test-deps program build test-build reproduce test fuzz bench install clean

all: build

deps:
	@./scripts/install-deps

test-deps:
	@./scripts/install-deps --test

# The program and its libraries only.
program: deps
	@cmake --preset $(PRESET) $(PROGRAM_ONLY) >/dev/null
	@cmake --build --preset $(PRESET) --target airsusp

# Everything, optimised: the program, the tests, the benchmarks and the Python module.
build: test-deps
	@cmake --preset $(PRESET) $(EVERYTHING) >/dev/null
	@cmake --build --preset $(PRESET)

# Everything under ASan and UBSan (any report fails the test that made it): what `make test`
# tests.
test-build: test-deps
	@cmake --preset $(TEST_PRESET) $(EVERYTHING) >/dev/null
	@cmake --build --preset $(TEST_PRESET)

reproduce: program
	@$(BUILD)/apps/airsusp reproduce --out $(OUT)

# Every test (GoogleTest, the command line, pytest, the docs' examples, the fuzz replays)
# in the sanitizer build, the libFuzzer targets, then the thesis' tests once more with the
# optimised program into $(OUT): its last line says whether every run ended as expected and
# where the report is.
test: program test-build fuzz
	@ctest --preset $(TEST_PRESET)
	@$(BUILD)/apps/airsusp reproduce --out $(OUT) > $(BUILD)/reproduce.log \
	  && tail -n 1 $(BUILD)/reproduce.log || { cat $(BUILD)/reproduce.log; exit 1; }

# The libFuzzer targets (fuzz/), built with Clang, ASan and UBSan and run for a bounded
# number of inputs each (their own build tree).
fuzz: test-deps
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz
	@ctest --preset fuzz

bench: build
	@./bench/reproduce_time $(BUILD)

# `airsusp` into $(PREFIX)/bin (`make install PREFIX=$HOME/.local`); the Python module
# with `cmake --install build/ci --component python` after `make build`.
install: program
	@cmake --install $(BUILD) --component program --prefix $(PREFIX)

clean:
	rm -rf build
