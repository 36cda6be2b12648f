# One-command set-up and the two entry points of the project:
#   make run    the main job (ROS 2 co-simulation at the default operating point)
#   make test   the whole test suite
# Both create or refresh the virtual environment in $(VENV) idempotently: each
# step below is a stamp file that is rebuilt only when its inputs change.

VENV    ?= .venv
PYTHON  ?= python3
PY      := $(VENV)/bin/python
PIP     := $(VENV)/bin/pip
STAMPS  := $(VENV)/.stamps
BUILD   := build/tribo_interfaces
PKGS    := tribo_common tribo_bearing_node excitation_node shaft_dynamics_node tribosim
PKG_META := $(foreach p,$(PKGS),src/$(p)/setup.py src/$(p)/setup.cfg src/$(p)/package.xml)
MSG_SRC := msg_defs/CMakeLists.txt msg_defs/package.xml $(wildcard msg_defs/msg/*.msg msg_defs/srv/*.srv)
export PIP_DISABLE_PIP_VERSION_CHECK := 1

.PHONY: all setup run test bench sweep lint clean distclean

all: setup

setup: $(STAMPS)/interfaces $(STAMPS)/packages $(STAMPS)/bytecode

$(PY):
	$(PYTHON) -m venv $(VENV)
	mkdir -p $(STAMPS)

# Pinned dependencies from the package index only (constraints.txt pins the tree).
$(STAMPS)/deps: requirements.txt constraints.txt | $(PY)
	$(PIP) install -q -r requirements.txt -c constraints.txt
	@mkdir -p $(STAMPS) && touch $@

# The wheels' exported rosidl CMake files carry the build machine's include paths.
$(STAMPS)/cmake-fix: $(STAMPS)/deps scripts/fix_rosidl_cmake_paths.py
	$(PY) scripts/fix_rosidl_cmake_paths.py $(VENV)
	@touch $@

# The interface package, generated with rosidl and installed into the venv prefix.
# Rebuilt when a .msg/.srv changes, or when numpy/Python (the extension's ABI) change.
$(STAMPS)/interfaces: $(STAMPS)/cmake-fix $(MSG_SRC)
	mkdir -p $(BUILD)
	cmake -S msg_defs -B $(BUILD) -DCMAKE_PREFIX_PATH=$(abspath $(VENV)) \
	  -DCMAKE_INSTALL_PREFIX=$(abspath $(VENV)) -DPython3_EXECUTABLE=$(abspath $(PY)) \
	  -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 \
	  || (cat $(BUILD).configure.log; exit 1)
	cmake --build $(BUILD) -j 2 > $(BUILD).build.log 2>&1 || (tail -50 $(BUILD).build.log; exit 1)
	cmake --install $(BUILD) > $(BUILD).install.log 2>&1 || (tail -50 $(BUILD).install.log; exit 1)
	$(PY) -c "from tribo_interfaces.srv import ComputeBearingForces"
	@touch $@

# The five ament_python packages, editable, with their console scripts in $(VENV)/bin.
$(STAMPS)/packages: $(STAMPS)/deps $(PKG_META)
	$(PIP) install -q --no-deps --no-build-isolation $(foreach p,$(PKGS),-e src/$(p))
	@touch $@

# Bytecode of the project's own modules, refreshed when one changes. Where the
# environment sets PYTHONDONTWRITEBYTECODE (these machines do), Python never writes it
# for the editable packages, and every node of a run compiled them again at start-up
# (0.2 s of CPU per process, measured: docs/design/communication_step.md 16.8).
PY_SRC := $(shell find src -name '*.py' -not -path '*/__pycache__/*')
$(STAMPS)/bytecode: $(PY_SRC) | $(STAMPS)/packages
	$(PY) -m compileall -q src > /dev/null
	@touch $@

# The ROS 2 co-simulation at the preset point (12,500 rpm, lubricated, 0.2 s: about
# six decay times of the slowest damped mode from the static start), recorded to
# bags/<run>/; figures and CSV in out/<run>/.
# Extra arguments for tribosim run: make run RUN_ARGS="--duration 0.005".
RUN_ARGS ?=
run: setup
	$(VENV)/bin/tribosim run --transport ros --config config/paper.yaml $(RUN_ARGS)

# The study's speed sweep (dry vs lubricated envelopes, figures, report.md) in out/sweep/,
# with the film-model comparison (isothermal vs thermal vs starved, issue 16).
sweep: setup
	$(VENV)/bin/tribosim sweep --config config/paper.yaml --workers 2 --resolve-resonance \
	  --compare-film-models --out out/sweep

test: setup
	$(PY) -m pytest

# Benchmark-only dependencies (ROSS as the co-simulation baseline), kept out of the
# test environment's requirements.
$(STAMPS)/bench-deps: benchmarks/requirements.txt $(STAMPS)/deps
	$(PIP) install -q -r benchmarks/requirements.txt
	@touch $@

bench: setup $(STAMPS)/bench-deps
	for b in benchmarks/bench_*.py; do echo "== $$b"; $(PY) $$b || exit 1; done

lint: setup
	$(VENV)/bin/ruff check src tests benchmarks scripts

clean:
	rm -rf build .pytest_cache

distclean: clean
	rm -rf $(VENV)
