# Makefile -- the two user commands `make run` and `make test`, plus `make bench`,
# `make codegen` and `make install`. Each does its own set-up first (mk/setup.sh, guarded
# by stamp files so a second run does none). Parts add themselves through their *.mk file;
# every fragment is mandatory (plain `include`), and each declares its library's link
# needs (X_LDLIBS) so a program links exactly the libraries it calls, each before the
# ones it calls, without --start-group.

BUILD   ?= build
CC      ?= cc
PYTHON  ?= python3
CFLAGS  ?= -O2 -g
WERROR  ?= -Werror
PREFIX  ?= /usr/local

CSTD      = -std=c99
WARN      = -Wall -Wextra $(WERROR)
CPPFLAGS += -D_POSIX_C_SOURCE=200809L -I.
ALL_CFLAGS = $(CSTD) $(WARN) $(CFLAGS) -MMD -MP
LDFLAGS  ?=

VENV        = .venv
VENV_PY     = $(VENV)/bin/python
SETUP_DEB   = $(BUILD)/.setup-debian
SETUP_VENV  = $(VENV)/.setup-stamp
SETUP       = $(SETUP_DEB) $(SETUP_VENV)

# Filled in by the parts below. LIBS: every library, for `make binaries` (a program links
# its own list, not this one).
LIBS        =
BINS        =
TEST_BINS   =
BENCH_TARGETS =

.PHONY: all setup run test bench codegen install clean
all: $(SETUP) binaries

# Leaf libraries first: a program's prerequisites name the libraries of the fragments
# before it (make expands them as it reads the rule). mk/boundaries.mk checks which folder
# may include and link which (README.md, Layout).
include generated/generated.mk
include robot/robot.mk
include params/params.mk
include drive/drive.mk
include tasks/tasks.mk
include plc_runtime/plc_runtime.mk
include twin/drive.mk
include twin/plant.mk
include twin/twin.mk
include twin/experiments/experiments.mk
include twin/demo/demo.mk
include services/services.mk
include tests/killsave/killsave.mk
include tests/support/support.mk
include cli/cli.mk
include codegen/codegen.mk
include tests/tests.mk
include tests/soak/soak.mk
include tests/bench/dynmodel.mk
include mk/boundaries.mk
include mk/portable.mk mk/layouts.mk
include tests/sanitize.mk tests/fuzz/fuzz.mk

.PHONY: binaries
binaries: $(LIBS) $(BINS)

setup: $(SETUP)

$(SETUP_DEB): mk/debian-packages.txt mk/setup.sh
	@mkdir -p $(@D)
	./mk/setup.sh debian
	@touch $@

$(SETUP_VENV): codegen/requirements.txt services/lcm/requirements.txt mk/setup.sh | $(SETUP_DEB)
	PYTHON=$(PYTHON) ./mk/setup.sh venv
	@touch $@

# The main job: a headless demo of the kinematics and the reference moves, then the whole
# application (tasks/tasks.cfg) on the twin in emulated X20CP1486 time, commanded like an
# HMI: motors on in the 8.3 order, home, the 9.6 moves, the circle jog; the profile table,
# then one JSON line of figures per motion (`plc demo tour`, README.md).
run: $(SETUP) binaries
	$(BUILD)/bin/delta demo
	$(BUILD)/bin/plc demo tour --profile

test: $(SETUP) check-boundaries check-portable check-vectors binaries $(TEST_BINS)
	BUILD=$(BUILD) ./tests/run_tests.sh

bench: $(SETUP) binaries $(BENCH_TARGETS)

$(BUILD)/obj/%.o: %.c | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -c $< -o $@

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
