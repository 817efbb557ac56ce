# Thin wrapper over CMake. `make run` maps the default scene headless; `make test` runs every test.
# Both install missing Debian packages first (tools/install-deps), then configure and build Release.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# CI (CI=true) builds with warnings as errors.
ifneq ($(CI),)
  CMAKE_FLAGS += -DTESTBED_WERROR=ON
endif

.PHONY: all deps configure build run test clean

all: build

deps:
	@tools/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD).configure.log 2>&1 || \
	  { cat $(BUILD).configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j $(JOBS)

run: build
	@tools/run-default $(BUILD)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
