# plc: the two commands a user types are `make render` and `make test`.
BUILD ?= build
JOBS ?= $(shell nproc)
SCENE ?= scenes/blinds/blinds.json
RENDER_TIME ?= 60
RENDER_ARGS ?= --time $(RENDER_TIME) --log out/$(basename $(notdir $(SCENE))).csv
REF_TIME ?= 3600
CONVERGE_TIME ?= 120
# ON: compile for this machine's CPU (-march=native; see CMakeLists.txt).
PLC_NATIVE ?= OFF

.PHONY: all deps plot-deps configure build render test test-slow test-asan fuzz fuzz-run bench experiment \
	experiment-compensation experiment-equal-time clean
FUZZ_TIME ?= 60

all: build

deps:
	@bash scripts/deps.sh

plot-deps:
	@bash scripts/deps.sh --plot

# Ninja for a new build folder when it is installed (make deps installs it): it compiles the
# tests while the library's last objects build, which Make's per-target order does not.
GENERATOR = $(if $(wildcard $(BUILD)/CMakeCache.txt),,$(if $(shell command -v ninja),-G Ninja))
configure: deps
	@cmake -S . -B $(BUILD) $(GENERATOR) -DCMAKE_BUILD_TYPE=Release -DPLC_NATIVE=$(PLC_NATIVE) > /dev/null

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# Progressive lightcuts on the default scene for about a minute: out/<scene>.exr, .png, .csv.
render: build
	@mkdir -p out
	$(BUILD)/plc render $(SCENE) $(RENDER_ARGS)

# The tests build what they run (plc_test_deps: not the benchmarks), and ctest runs one more
# test than there are cores: the statistical tests' small images leave cores idle between
# their passes.
test: configure
	@cmake --build $(BUILD) -j $(JOBS) --target plc_test_deps
	@cd $(BUILD) && ctest --output-on-failure -j $(shell echo $$(( $(JOBS) + 1 ))) -LE slow

test-slow: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -L slow

# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer, in its own build tree.
test-asan: deps
	@cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLC_SANITIZE=ON -DPLC_CUDA_CHECK=OFF \
	    -DPLC_BUILD_BENCH=OFF > /dev/null
	@cmake --build $(BUILD)-asan -j $(JOBS)
	@cd $(BUILD)-asan && ctest --output-on-failure -j $(JOBS)

# libFuzzer (clang, ASan+UBSan) on the JSON scene loader, the OBJ/MTL path, the Mitsuba XML
# and the glTF loaders, and Mitsuba's serialized meshes. fuzz-run runs each target for
# FUZZ_TIME seconds from the seed corpus in fuzz/corpus; crashes land in build-fuzz/crashes
# (add each, fixed, to tests/bad-inputs).
fuzz: deps
	@cmake -S . -B $(BUILD)-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLC_FUZZ=ON \
	    -DPLC_BUILD_TESTS=OFF -DPLC_BUILD_BENCH=OFF -DPLC_CUDA_CHECK=OFF > /dev/null
	@cmake --build $(BUILD)-fuzz -j $(JOBS) --target scene_json_fuzzer obj_mtl_fuzzer mitsuba_xml_fuzzer gltf_fuzzer serialized_fuzzer

fuzz-run: fuzz
	@mkdir -p $(BUILD)-fuzz/crashes $(BUILD)-fuzz/corpus/scene_json $(BUILD)-fuzz/corpus/obj_mtl $(BUILD)-fuzz/corpus/mitsuba_xml $(BUILD)-fuzz/corpus/gltf \
	    $(BUILD)-fuzz/corpus/serialized
	$(BUILD)-fuzz/fuzz/scene_json_fuzzer -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(BUILD)-fuzz/crashes/ \
	    $(BUILD)-fuzz/corpus/scene_json fuzz/corpus/scene_json
	$(BUILD)-fuzz/fuzz/obj_mtl_fuzzer -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(BUILD)-fuzz/crashes/ \
	    $(BUILD)-fuzz/corpus/obj_mtl fuzz/corpus/obj_mtl
	$(BUILD)-fuzz/fuzz/mitsuba_xml_fuzzer -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(BUILD)-fuzz/crashes/ \
	    $(BUILD)-fuzz/corpus/mitsuba_xml fuzz/corpus/mitsuba_xml
	$(BUILD)-fuzz/fuzz/gltf_fuzzer -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(BUILD)-fuzz/crashes/ \
	    $(BUILD)-fuzz/corpus/gltf fuzz/corpus/gltf
	$(BUILD)-fuzz/fuzz/serialized_fuzzer -max_total_time=$(FUZZ_TIME) -artifact_prefix=$(BUILD)-fuzz/crashes/ \
	    $(BUILD)-fuzz/corpus/serialized fuzz/corpus/serialized

bench: build
	@$(BUILD)/bench/plc_bench
	@$(BUILD)/bench/plc_e2e path
	@$(BUILD)/bench/plc_e2e lightcuts scenes/cornell-box/cornell-box.json 16 10000 100000
	@$(BUILD)/bench/plc_e2e lightcuts scenes/blinds/blinds.json 16 10000 100000

# The convergence experiment (the paper's Figure 1, right) on the default scene: a long
# path-traced reference (kept once made), then RMS over time per alpha and for path tracing.
experiment: build plot-deps
	@mkdir -p out
	@test -f out/blinds-ref.exr || $(BUILD)/plc reference scenes/blinds/blinds.json --time $(REF_TIME) -o out/blinds-ref.exr
	$(BUILD)/plc converge scenes/blinds/blinds.json --reference out/blinds-ref.exr --time $(CONVERGE_TIME) \
	    --with-path -o out/converge.csv

# Clamping relaxation with and without compensation (docs/results.md): alpha 0 and 2/3, each
# without and with --compensate, COMP_TIME seconds each, on the glossy Cornell box (128x128)
# and the blinds (256x256), against path-traced references (kept once made).
COMP_TIME ?= 600
experiment-compensation: build plot-deps
	@mkdir -p out
	@test -f out/cornell-glossy-128-ref.exr || $(BUILD)/plc reference scenes/cornell-glossy/cornell-glossy.json \
	    --width 128 --height 128 --time $(REF_TIME) -o out/cornell-glossy-128-ref.exr
	$(BUILD)/plc converge scenes/cornell-glossy/cornell-glossy.json --width 128 --height 128 --threads 2 \
	    --reference out/cornell-glossy-128-ref.exr --alphas 0,0.667 --compensation off,on --time $(COMP_TIME) \
	    --images -o out/converge-cornell-glossy.csv
	@test -f out/blinds-256-ref.exr || $(BUILD)/plc reference scenes/blinds/blinds.json \
	    --width 256 --height 256 --time $(REF_TIME) -o out/blinds-256-ref.exr
	$(BUILD)/plc converge scenes/blinds/blinds.json --width 256 --height 256 --threads 2 \
	    --reference out/blinds-256-ref.exr --alphas 0,0.667 --compensation off,on --time $(COMP_TIME) \
	    --images -o out/converge-blinds-256.csv

# The equal-time suite (issue 10): path tracer against progressive lightcuts for 120 s each on
# blinds (512x512), sunpatch, cornell-box and cornell-glossy (256x256), against cached
# path-traced references (out/refs, made once, REF_TIME s each): docs/results/equal-time.md
# and one plot per scene.
experiment-equal-time: build plot-deps
	PLC=$(BUILD)/plc bash tools/equal_time.sh --ref-time $(REF_TIME)

clean:
	rm -rf $(BUILD)
