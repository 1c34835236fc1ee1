# Thin wrapper over CMake presets. `make test` and `make demo` work on a fresh
# Debian 12 machine: each installs what is missing and builds first.

# Debian packages FarSight builds and runs with (DESIGN.md "Dependencies").
# cyclonedds-tools carries idlc and ddsperf; it is only a *recommended*
# package of cyclonedds-dev, so it is named here.
DEB_PACKAGES := cmake ninja-build g++ make pkg-config git \
  cyclonedds-dev cyclonedds-tools \
  libeigen3-dev libopencv-dev libopencv-contrib-dev \
  libprotobuf-dev protobuf-compiler \
  liboctomap-dev octomap-tools \
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev libcpp-httplib-dev libzstd-dev \
  libgtest-dev libgmock-dev libbenchmark-dev

# CI sets CI=true: warnings become errors there.
PRESET ?= $(if $(filter true,$(CI)),ci,default)
BUILD_DIR := build/$(PRESET)
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
JOBS ?= $(shell nproc)
# The independent MCAP reader (@mcap/core, npm) the MCAP cross-check test runs.
MCAP_JS := tests/mcap_js

.PHONY: deps build test test-debug demo bench models eval-held-out clean

deps:
	@missing=$$(for p in $(DEB_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "make deps: installing$$(echo $$missing | sed 's/^/ /')"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	else \
	  echo "make deps: all $(words $(DEB_PACKAGES)) Debian packages present"; \
	fi
	@if [ ! -d $(MCAP_JS)/node_modules ] || [ $(MCAP_JS)/package-lock.json -nt $(MCAP_JS)/node_modules ]; then \
	  if command -v npm >/dev/null 2>&1 && \
	     npm ci --prefix $(MCAP_JS) --no-audit --no-fund --loglevel=error --fetch-retries=1 --fetch-timeout=30000; then \
	    touch $(MCAP_JS)/node_modules; \
	    echo "make deps: npm modules for the MCAP cross-check installed in $(MCAP_JS)"; \
	  else \
	    rm -rf $(MCAP_JS)/node_modules; \
	    echo "make deps: warning: npm missing or the registry unreachable; $(MCAP_JS) not installed, its test will skip"; \
	  fi; \
	else \
	  echo "make deps: npm modules in $(MCAP_JS) up to date"; \
	fi

$(BUILD_DIR)/build.ninja:
	$(MAKE) deps
	cmake --preset $(PRESET)

build: $(BUILD_DIR)/build.ninja
	cmake --build --preset $(PRESET) -j $(JOBS)

test: deps build
	ctest --preset $(PRESET)

# The same suite under AddressSanitizer and UBSan.
test-debug:
	$(MAKE) PRESET=debug test

demo: deps build
	$(BUILD_DIR)/bin/farsight demo

# The shipped models, rebuilt reproducibly from simulator data (fixed seeds):
# labelled cells from every bundled scenario -> the geometry MLP; rendered
# frames of five scenarios -> the N pyramid learner's CNN, RBF centres and
# default weights (n-cnn, n-rbf).
MODEL_DATA := build/models
models: deps build
	mkdir -p $(MODEL_DATA) models
	$(BUILD_DIR)/bin/farsight label --sim --seconds 40 --period 0.5 --max-per-class 1500 --seed 1 --out $(MODEL_DATA)/sim-cells.pb
	$(BUILD_DIR)/bin/farsight train geometry --data $(MODEL_DATA)/sim-cells.pb --hidden 10 --seed 1 \
	  --out models/geometry_mlp.pb
	$(BUILD_DIR)/bin/farsight-train-pyramid --seed 7 --out models/pyramid_model.pb

bench: deps build
	tests/bench/bus_vs_ddsperf.sh $(BUILD_DIR)/bin

# The N learners on each scenario with an offline model trained without it
# (the shipped one has seen every scored scenario): key=value lines.
eval-held-out: deps build
	tools/eval/pyramid_held_out.sh $(BUILD_DIR)/bin build/held-out

clean:
	rm -rf build
