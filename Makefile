# The two commands a user types: `make reproduce` and `make test`.
# Both install missing Debian packages, configure and build first.
MAKEFLAGS += --no-print-directory
PRESET ?= ci
BUILD  := build/$(PRESET)
OUT    ?= results

.PHONY: all deps configure build reproduce test fuzz bench clean

all: build

deps:
	@./scripts/install-deps

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET)

reproduce: build
	@$(BUILD)/apps/airsusp reproduce --out $(OUT)

test: build fuzz
	@ctest --preset $(PRESET)

# The libFuzzer target of the scenario loader, built with Clang and run for a bounded
# number of inputs (its own build tree).
fuzz: deps
	@cmake --preset fuzz >/dev/null
	@cmake --build --preset fuzz
	@ctest --preset fuzz

bench: build
	@./bench/reproduce_time $(BUILD)

clean:
	rm -rf build
