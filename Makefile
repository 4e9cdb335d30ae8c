# Two commands do everything on a fresh Debian machine:
#   make run    set up, then run scene 3 with LADFN and the shipped model -> results/scene3/
#   make test   set up, then run the test suite (what .ci/run calls)
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
COMPILED := $(VENV)/.compiled
KERNELS := $(shell grep -rl --include='*.py' '@njit' ladfn_sumo)
SUDO   := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: setup run test system-packages clean

setup: system-packages $(STAMP) $(COMPILED)

# open3d links libusb-1.0 at import time; Debian does not ship it by default.
system-packages:
	@ldconfig -p | grep -q 'libusb-1.0.so.0' || { \
	  echo "installing libusb-1.0-0 (needed by open3d)"; \
	  $(SUDO) apt-get install -y -q libusb-1.0-0 >/dev/null 2>&1 || \
	  { $(SUDO) apt-get update -q >/dev/null && $(SUDO) apt-get install -y -q libusb-1.0-0 >/dev/null; }; }

# torch is installed first, pinned, so pip takes the CPU build on disk and never
# resolves an unpinned torch to a multi-GB CUDA build.
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q torch==2.13.0
	$(PY) -m pip install -q -e '.[test]'
	touch $(STAMP)

# numba compiles a kernel at its first call and caches it: here, once, so that the first run is
# as fast as the tenth (again whenever a kernel's file changes).
$(COMPILED): $(STAMP) $(KERNELS)
	$(PY) -m ladfn_sumo.compile
	touch $(COMPILED)

run: setup
	$(PY) -m ladfn_sumo.run scenarios/scene3.sumocfg --out results/scene3 --overwrite

test: setup
	$(PY) -m ruff check .
	$(PY) -m pytest -q -n auto --dist loadgroup

clean:
	rm -rf $(VENV) results
