# The project's commands. `make help` lists them; README.md explains them.
SHELL := /bin/bash
PYTHON ?= python3.11
# The DDS domain of `make test`/`make demo`/`make bench`: an exported ROS_DOMAIN_ID wins, as with
# every ROS tool; else GACC_DOMAIN_ID (make test GACC_DOMAIN_ID=7); else one of its own (1..100,
# from this make's PID), so runs side by side on one machine do not hear each other.
GACC_DOMAIN_ID ?= $(shell echo $$(( $$$$ % 100 + 1 )))
DOMAIN_ID := $(if $(strip $(ROS_DOMAIN_ID)),$(strip $(ROS_DOMAIN_ID)),$(GACC_DOMAIN_ID))
TESTS ?= tests
PYTEST_ARGS ?=
# test processes (pytest-xdist); 0: one process. The Ray tests, and the ROS tests, each run one at a time (tests/conftest.py)
TEST_WORKERS ?= 2
XDIST = $(if $(filter 0,$(TEST_WORKERS)),,-n $(TEST_WORKERS) --dist loadgroup)
# Every ROS process the targets start stays on this machine and in its own domain.
ROS_LOCAL = . install/setup.sh && export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST ROS_DOMAIN_ID=$(DOMAIN_ID)

.PHONY: help setup test test-fast demo bench clean

help:
	@echo "make setup   .venv (requirements.lock), gacc_msgs into install/, gacc_ros editable"
	@echo "make test    setup, then the tests (real rclpy, DDS on loopback; two processes, TEST_WORKERS=0: one)"
	@echo "make test-fast  setup, then the tests not marked slow (under 2 minutes; every package)"
	@echo "make demo    setup, then the main job on the embedded default (gacc demo)"
	@echo "make bench   setup, then benchmarks/bench_*.py -> benchmarks/out/<name>.json"
	@echo "make clean   remove build/ and install/ (keeps .venv and the download cache)"

setup:
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "setup: error: $(PYTHON) not found on PATH (the ROS 2 wheels need CPython 3.11); set PYTHON=..." >&2; exit 2; }
	@$(PYTHON) scripts/setup_workspace.py

test: setup
	@$(ROS_LOCAL) && echo "test: ROS_DOMAIN_ID=$$ROS_DOMAIN_ID ROS_AUTOMATIC_DISCOVERY_RANGE=$$ROS_AUTOMATIC_DISCOVERY_RANGE" \
		&& python -m pytest $(XDIST) $(TESTS) $(PYTEST_ARGS)

test-fast: setup
	@$(ROS_LOCAL) && echo "test-fast: ROS_DOMAIN_ID=$$ROS_DOMAIN_ID ROS_AUTOMATIC_DISCOVERY_RANGE=$$ROS_AUTOMATIC_DISCOVERY_RANGE" \
		&& python -m pytest $(XDIST) $(TESTS) -m "not slow" $(PYTEST_ARGS)

demo: setup
	@$(ROS_LOCAL) && gacc demo

bench: setup
	@$(ROS_LOCAL) && python benchmarks/run.py

clean:
	rm -rf build install
