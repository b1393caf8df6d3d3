# locoman: `make run` runs the ball scenario end to end, `make test` passes the tests.
# Both create .venv on a fresh machine and install from pyproject.toml.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
export MUJOCO_GL ?= egl
export PYOPENGL_PLATFORM ?= egl

.PHONY: venv run test lint bench clean system-deps

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --no-cache-dir --upgrade pip
	$(BIN)/python -m pip install --quiet --no-cache-dir -e '.[dev,robots]'
	touch $(STAMP)

venv: $(STAMP)

# Debian libraries for headless rendering (EGL through Mesa, OSMesa as fallback) and the
# chromium the viewer's browser tests drive (Playwright, no browser download); needs root.
SYSTEM_PACKAGES := libegl1 libgles2 libgl1-mesa-dri libosmesa6 chromium
system-deps:
	@if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = "0" ]; then \
	  (dpkg -s $(SYSTEM_PACKAGES) >/dev/null 2>&1) || \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
	     $(SYSTEM_PACKAGES) >/dev/null); \
	else echo "system-deps: not root or no apt-get; skipping (install $(SYSTEM_PACKAGES))"; fi

# The ball scenario end to end on the embedded defaults (MuJoCo): plan, then walk and grasp;
# the plan, the run's JSON summary, its plot and its video go into out/.
run: venv system-deps
	mkdir -p out
	$(BIN)/locoman plan --target 2.0 0.0 0.10 --json out/plan.json --plot out/plan.png
	$(BIN)/locoman run ball --json out/ball.json --plot out/ball.png --video out/ball.mp4

lint: venv
	$(BIN)/ruff check src tests benchmarks examples
	$(BIN)/ruff format --check src tests benchmarks examples
	$(BIN)/mypy
	$(BIN)/lint-imports

test: venv system-deps lint
	$(BIN)/python -m pytest -q -n 2

bench: venv
	$(BIN)/locoman bench hqp --json out/bench_hqp.json

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache
