# Front door for a fresh Debian 12 machine: `make demo` and `make test` install what is missing,
# configure, build and run. Everything else is plain CMake (see README.md).
BUILD ?= build
XFEAT_SHARED ?= $(abspath ../shared)
# Warnings are errors in CI (CI=true), advisory elsewhere.
WERROR ?= $(if $(filter true 1,$(CI)),ON,OFF)
CMAKE_ARGS ?=

.PHONY: deps configure build demo test bench clean

deps:
	scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DXFEAT_WERROR=$(WERROR) \
	  -DXFEAT_SHARED=$(XFEAT_SHARED) $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD)

demo: build
	$(BUILD)/bin/xfeat extract $(XFEAT_SHARED)/golden/tum_00.pgm

test: build
	cd $(BUILD) && XFEAT_SHARED=$(XFEAT_SHARED) ctest --output-on-failure -j2

bench: build
	$(BUILD)/bin/xfeat bench --frames 50

clean:
	rm -rf $(BUILD)
