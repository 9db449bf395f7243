# cfdemrun: the only commands a newcomer needs.
#   make demo   set up everything, then run the default scene (dry column collapse)
#   make test   set up everything, then run the test suite
#   make bench  set up everything, then run the benchmarks (results in bench-results/)
BUILD  ?= build
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
NP     ?= 2

.PHONY: setup system liggghts_choice engine solver venv demo test bench clean

setup: system liggghts_choice solver venv

system:
	@bash scripts/setup_system.sh $(BUILD)

# Debian's LIGGGHTS unless `make engine` built one for this CPU (about 8 min, cached outside the
# work tree) and found it faster here; then the solver links against that one.
liggghts_choice: system
	@bash scripts/build_liggghts.sh $(BUILD)

engine: system
	@CFDEMRUN_NATIVE_LIGGGHTS=1 bash scripts/build_liggghts.sh $(BUILD)
	@bash scripts/build_solver.sh $(BUILD)

# The coupled CFD-DEM solver, built with wmake against Debian's OpenFOAM and the engine in use
# (skipped when up to date).
solver: system liggghts_choice
	@bash scripts/build_solver.sh $(BUILD)

venv: $(STAMP)

$(STAMP): pyproject.toml | system
	@test -x $(PY) || python3 -m venv $(VENV)
	@$(PY) -m pip install -q --upgrade pip
	@$(PY) -m pip install -q -e '.[test]'
	@touch $(STAMP)

demo: setup
	@$(VENV)/bin/cfdemrun collapse --np $(NP) --out runs/collapse --resume

# The import layers (pyproject.toml [tool.importlinter]) first: an upward import fails the suite.
# The Slurm tests start their own one-node cluster from Debian's slurm-wlm (installed here).
# Two workers, a test module to each, share the two cores (tests/conftest.py: a test marked cores(2)
# has them both), and take the modules in conftest's order, the long one-core ones first (hence
# --no-loadscope-reorder). The 25 slowest tests are listed at the end: the suite must keep within
# 25 minutes on 2 cores.
test: setup
	@bash scripts/local_slurm.sh install
	@$(VENV)/bin/lint-imports
	@$(VENV)/bin/python -m pytest -q -ra --durations=25 -n 2 --dist loadscope --no-loadscope-reorder

bench: setup
	@$(VENV)/bin/cfdemrun bench collapse
	@$(VENV)/bin/cfdemrun bench dambreak
	@$(VENV)/bin/cfdemrun bench error_budget collapse_submerged
	@$(VENV)/bin/cfdemrun bench error_budget slide_submerged
	@$(VENV)/bin/cfdemrun bench static_bed
	@$(VENV)/bin/cfdemrun bench dem_speed
	@$(VENV)/bin/cfdemrun bench dem_limit
	@$(VENV)/bin/cfdemrun bench coupled_cost
	@$(VENV)/bin/cfdemrun bench pressure_solver
	@$(VENV)/bin/cfdemrun bench pressure_tolerance
	@$(VENV)/bin/cfdemrun bench balance
	@$(VENV)/bin/cfdemrun bench scaling
	@$(VENV)/bin/cfdemrun bench waves
	@$(VENV)/bin/cfdemrun bench impulse_slides

clean:
	rm -rf runs .pytest_cache
