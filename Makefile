# Each target bootstraps .venv on first use (or when pyproject.toml changes).
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
BENCH_STAMP := $(VENV)/.installed-bench
OUT ?= out

.PHONY: demo test test-all bench bench-controller clean screenshot

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

$(BENCH_STAMP): $(STAMP)
	$(PY) -m pip install --quiet -e '.[dev,bench]'
	touch $(BENCH_STAMP)

# The most complete scenario so far: TALOS and a simulated human carry the 20.7 kg table;
# the human leads along a replayed human-human carriage, TALOS walks where its table
# predictor says the table is going (predictor -> NMPC walking pattern generator ->
# whole-body controller -> plant), with a Meshcat replay. Then TALOS alone following
# the same carriage at full human speed, with a top view.
demo: $(STAMP)
	mkdir -p $(OUT)
	$(VENV)/bin/drake-carry carry --html $(OUT)/carry.html --log $(OUT)/carry.csv
	$(VENV)/bin/drake-carry follow --html $(OUT)/follow.html --plots $(OUT)

test: $(STAMP)
	$(VENV)/bin/ruff check .
	$(PY) -m pytest -q -m "not slow"

test-all: $(STAMP)
	$(PY) -m pytest -q

bench: $(BENCH_STAMP)
	$(PY) benchmarks/run.py

bench-controller: $(STAMP)
	$(PY) benchmarks/bench_controller.py

# Render a Meshcat replay to PNG in headless Chromium (apt-get install chromium).
# `make screenshot REPLAY=file.html [AT=seconds]` renders an existing replay (at a replay
# time if given); by default a short walk.
REPLAY ?= $(OUT)/walk.html
screenshot: $(STAMP)
	test -f $(REPLAY) || $(VENV)/bin/drake-carry walk --path straight --speed 0.4 --distance 1.2 --html $(REPLAY)
	$(PY) scripts/screenshot_replay.py $(REPLAY) $(basename $(REPLAY)).png $(if $(AT),--time $(AT))

clean:
	rm -rf $(VENV) $(OUT)
