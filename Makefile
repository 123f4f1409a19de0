# The two commands of the README:
#   make walk   installs what is missing, builds in Release and runs the default walk
#   make test   installs what is missing, builds in Release and runs every test
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
OUT ?= out

.PHONY: all deps configure build walk test bench clean

all: build

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

walk: build
	@mkdir -p $(OUT)
	$(BUILD)/apps/hrom-walk --output $(OUT)/walk.csv --summary

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

bench: build
	$(BUILD)/apps/hrom-bench-core

clean:
	rm -rf $(BUILD) $(OUT)
