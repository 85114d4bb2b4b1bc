# experiments.mk -- libtwin_exper.a, the chapter-9 commissioning experiments on the twin
# (twin/experiments/: `plc experiment NAME`), linked into the plc binary, and
# its tests tests/experiments/test_*.c. Included after twin.mk (it links libtwin.a).
EXPER_SRC := $(wildcard twin/experiments/*.c)
EXPER_OBJ := $(EXPER_SRC:%.c=$(BUILD)/obj/%.o)
EXPER_LIB := $(BUILD)/lib/libtwin_exper.a
LIBS += $(EXPER_LIB)
# Link needs: the twin and what it calls (TWIN_LIBS, TWIN_LDLIBS of twin.mk).
EXPER_LIBS = $(EXPER_LIB) $(TWIN_LIBS)

$(BUILD)/obj/twin/experiments/exper_cli.o: CPPFLAGS += \
    -DEXPER_DEFAULT_DRIVE_PARAMS='"$(CURDIR)/twin/acopos.params"'

$(EXPER_LIB): $(EXPER_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# Into the plc binary, before the twin's libraries (plc_main.c calls plc_experiment_main).
PLC_APP_LIBS := $(EXPER_LIB) $(PLC_APP_LIBS)
$(PLC_BIN) $(PLC_INSTALL_DIR)/plc: $(EXPER_LIB)

$(BUILD)/tests/experiments/test_%: tests/experiments/test_%.c $(EXPER_LIBS) $(PLC_LIB) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(EXPER_LIBS) $(PLC_LIB) -lcmocka \
	    $(TWIN_LDLIBS) $(PLC_LDLIBS)
# The CLI test runs the plc binary.
$(BUILD)/tests/experiments/test_experiment_cli: $(PLC_BIN)
