# granular-keff workflow. `make demo` and `make test` do all set-up on a fresh Debian machine.
SHELL := /bin/bash
BUILD ?= build
JOBS ?= 2
BUILD_TYPE ?= Release
CMAKE_FLAGS ?=

# Exactly the Debian packages the project needs (installed without recommends: liggghts
# recommends ParaView).
DEBS := cmake g++ make pkg-config git \
  libgtest-dev libgmock-dev libbenchmark-dev \
  libhdf5-dev libsuitesparse-dev libopenblas-dev libmetis-dev \
  libhypre-dev libopenmpi-dev openmpi-bin libcgal-dev libtbb-dev libgmp-dev libmpfr-dev libboost-dev \
  libeigen3-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev \
  liggghts libliggghts-dev gnuplot-nox \
  libgmsh-dev libgetfem-dev python3 \
  python3-dev pybind11-dev python3-numpy python3-scipy python3-pytest python3-matplotlib python3-h5py

BIN := $(BUILD)
PACKER := $(BIN)/packer/packer
THERMAL := $(BIN)/thermal/thermal

.PHONY: deps build test clean sanitize install

deps:
	@exec 9> /tmp/granular-keff-deps.lock; flock 9; missing=""; for p in $(DEBS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO apt-get update && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y --no-install-recommends $$missing; \
	else echo "deps: all Debian packages present"; fi

# One build at a time per build directory: two `make demo` runs started together share it.
build: deps
	@mkdir -p $(BUILD)
	flock $(BUILD)/.build.lock sh -c 'cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS) && \
	  cmake --build $(BUILD) -j$(JOBS)'


# AddressSanitizer + UBSan (any UB report fails the test). Leak checking is off: Open MPI,
# hwloc and LIGGGHTS leave allocations at exit in dlopen'd components LSan cannot attribute.
sanitize:
	$(MAKE) build BUILD=build-asan BUILD_TYPE=RelWithDebInfo CMAKE_FLAGS="-DGK_SANITIZE=ON -DGK_BUILD_BENCH=OFF"
	cd build-asan && ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

# The Python module granular_keff and the materials/gases database it reads, below PREFIX
# (DESTDIR=/staging is honoured). Debian's python3 finds /usr/local/lib/python3.X/dist-packages.
PREFIX ?= /usr/local
install:
	$(MAKE) build CMAKE_FLAGS="$(CMAKE_FLAGS) -DCMAKE_INSTALL_PREFIX=$(PREFIX)"
	cmake --install $(BUILD)

clean:
	rm -rf $(BUILD) build-asan runs

include pipeline/pipeline.mk
