# killsave.mk -- the SIGKILL-during-persistence test of the whole application (issue 10 item 8):
# tests/killsave/test_*.c link the application (libtasks), the twin and the runtime; `make
# test` runs 300 kills emulated and 12 in real time, `make kill-soak KILLS=N RT_KILLS=M` longer
# campaigns. Included after twin.mk.
KILLSAVE_LIBS = $(TASKS_LIB) $(TWIN_LIBS) $(PLC_LIB)
KILLSAVE_LDLIBS = $(TASKS_LDLIBS) $(TWIN_LDLIBS) $(PLC_LDLIBS)
$(BUILD)/tests/killsave/test_%: tests/killsave/test_%.c $(KILLSAVE_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -DKILLSAVE_CONFIG='"$(CURDIR)/tasks/tasks.cfg"' $(ALL_CFLAGS) $(LDFLAGS) \
	    -o $@ $< $(KILLSAVE_LIBS) -lcmocka $(KILLSAVE_LDLIBS)

KILLS ?= 3000
RT_KILLS ?= 100
.PHONY: kill-soak
kill-soak: $(SETUP) $(BUILD)/tests/killsave/test_plc_killsave
	KILLSAVE_KILLS=$(KILLS) KILLSAVE_RT_KILLS=$(RT_KILLS) $(BUILD)/tests/killsave/test_plc_killsave
