# The two commands a user types: `make reproduce` and `make test`.
# Both install missing Debian packages, configure and build first.
MAKEFLAGS += --no-print-directory
PRESET ?= ci
BUILD  := build/$(PRESET)
OUT    ?= results

.PHONY: all deps configure build reproduce test bench clean

all: build

deps:
	@./scripts/install-deps

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET)

reproduce: build
	@$(BUILD)/apps/airsusp reproduce --out $(OUT)

test: build
	@ctest --preset $(PRESET)

bench: build
	@./bench/reproduce_time $(BUILD)

clean:
	rm -rf build
