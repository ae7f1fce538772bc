# EndMill Studio: every target sets up what it needs on a fresh machine.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
SYSDEPS := $(VENV)/.system-deps

# Run under a virtual X display when there is no real one (CI, SSH sessions).
ifeq ($(strip $(DISPLAY)),)
XRUN := xvfb-run -a -s "-screen 0 1920x1080x24"
else
XRUN :=
endif

.PHONY: run test lint bench screenshot screenshots sweep clean

run: $(STAMP) $(SYSDEPS)
	$(XRUN) $(PY) main.py

test: lint
	QT_API=pyside6 $(XRUN) $(PY) -m pytest -n 2 --dist loadgroup --no-loadscope-reorder

lint: $(STAMP) $(SYSDEPS)
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(VENV)/bin/lint-imports

# Every valid design exports: SWEEP seeded designs (SWEEP_SEED) built, written as STEP, read
# back and checked sound and of their volume; pytest's summary gives the count, the failures
# (each with its design's fields and the error) and the time.
SWEEP ?= 200
SWEEP_SEED ?= 2411
sweep: $(STAMP) $(SYSDEPS)
	STEP_SWEEP=$(SWEEP) STEP_SWEEP_SEED=$(SWEEP_SEED) $(PY) -m pytest tests/cad/test_step_sweep.py \
		-q -p no:cacheprovider --durations=5

bench: $(STAMP) $(SYSDEPS)
	$(XRUN) $(PY) benchmarks/run_all.py; status=$$?; \
	$(PY) scripts/benchmark_table.py && exit $$status

screenshot: $(STAMP) $(SYSDEPS)
	$(XRUN) $(PY) scripts/window_screenshot.py assets/window.png

# the window filling screens of the sizes the README promises, each a virtual X server
screenshots: $(STAMP) $(SYSDEPS)
	for size in 1280x800 1366x768 1600x1000 1920x1080 2560x1440; do \
		$(PY) scripts/window_screenshot.py --screen $$size || exit 1; done

$(VENV)/bin/python:
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP): pyproject.toml | $(VENV)/bin/python
	$(PY) -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

$(SYSDEPS): scripts/system-deps.sh | $(VENV)/bin/python
	bash scripts/system-deps.sh
	touch $(SYSDEPS)

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .ruff_cache
