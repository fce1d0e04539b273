# Front door for a fresh Debian 12 machine: `make demo` and `make test` install what is missing,
# configure, build and run. Everything else is plain CMake (see README.md).
BUILD ?= build
XFEAT_SHARED ?= $(abspath ../shared)
# Warnings are errors in CI (CI=true), advisory elsewhere.
WERROR ?= $(if $(filter true 1,$(CI)),ON,OFF)
CMAKE_ARGS ?=

.PHONY: deps configure build demo test test-aarch64 test-browser bench clean

deps:
	scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DXFEAT_WERROR=$(WERROR) \
	  -DXFEAT_SHARED=$(XFEAT_SHARED) $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD)

# The main job: track a camera when there is one, else the TUM sequence of ../shared, writing the
# match stream and one picture per frame.
SOURCE ?= $(if $(wildcard /dev/video0),v4l2:/dev/video0,images:$(XFEAT_SHARED)/data/tum_fr2_desk)
demo: build
	$(BUILD)/bin/xfeat track --source $(SOURCE) --out $(BUILD)/track.jsonl --draw $(BUILD)/track_draw
	@echo "match stream: $(BUILD)/track.jsonl, pictures: $(BUILD)/track_draw/"

test: build
	cd $(BUILD) && XFEAT_SHARED=$(XFEAT_SHARED) ctest --output-on-failure -j2

# The same suite as aarch64 (Cortex-A53) code under qemu-aarch64: xfeat-codegen from the host
# build, a cross build in $(CROSS_BUILD), ctest there (scripts/test-aarch64.sh).
CROSS_BUILD ?= $(BUILD)-aarch64
test-aarch64: configure
	scripts/install-deps.sh --cross-aarch64
	HOST_BUILD=$(BUILD) CROSS_BUILD=$(CROSS_BUILD) WERROR=$(WERROR) XFEAT_SHARED=$(XFEAT_SHARED) \
	  scripts/test-aarch64.sh

# The live view in a real browser: Debian's chromium, headless, driven by puppeteer-core from
# tests/browser (npm ci: the locked versions; no browser is downloaded). Saves a screenshot.
BROWSER_TESTS = tests/browser
$(BROWSER_TESTS)/node_modules/.package-lock.json: $(BROWSER_TESTS)/package-lock.json
	cd $(BROWSER_TESTS) && npm ci --no-audit --no-fund

test-browser: build $(BROWSER_TESTS)/node_modules/.package-lock.json
	XFEAT_SHARED=$(XFEAT_SHARED) node $(BROWSER_TESTS)/live_view_test.js --xfeat $(BUILD)/bin/xfeat \
	  --screenshot $(BUILD)/live_view.png

bench: build
	$(BUILD)/bin/xfeat bench --frames 50

clean:
	rm -rf $(BUILD) $(CROSS_BUILD)
