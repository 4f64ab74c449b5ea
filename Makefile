# plc: the two commands a user types are `make render` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
SCENE ?= scenes/cornell-box/cornell-box.json
RENDER_ARGS ?=

.PHONY: all deps configure build render test test-slow bench clean

all: build

deps:
	@bash scripts/deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

render: build
	@mkdir -p out
	$(BUILD)/plc render $(SCENE) $(RENDER_ARGS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE slow

test-slow: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L slow

bench: build
	@$(BUILD)/bench/plc_bench

clean:
	rm -rf $(BUILD)
