# demo.mk -- libtwin_demo.a, `plc demo MOVE` (twin/demo/): the reference moves with
# the whole application on the twin, commanded like an HMI, linked into the plc binary; its
# tests tests/demo/test_*.c. Included after experiments.mk (it links libtwin.a).
DEMO_SRC := $(wildcard twin/demo/*.c)
DEMO_OBJ := $(DEMO_SRC:%.c=$(BUILD)/obj/%.o)
DEMO_LIB := $(BUILD)/lib/libtwin_demo.a
LIBS += $(DEMO_LIB)

# The table it runs without --config: the source tree's (the twin's own defaults are twin.mk's).
$(BUILD)/obj/twin/demo/demo_run.o: CPPFLAGS += \
    -DDEMO_DEFAULT_CONFIG='"$(CURDIR)/tasks/tasks.cfg"'

# --plot runs the source tree's figure tool with the LCM types generated in this build.
$(BUILD)/obj/twin/demo/demo_cli.o: CPPFLAGS += -DPLC_SOURCE_DIR='"$(CURDIR)"' \
    -DPLC_LCM_PY_DIR='"$(CURDIR)/$(BUILD)/gen/lcm/python"'

$(DEMO_LIB): $(DEMO_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# Into the plc binary, before the twin's libraries (plc_main.c calls plc_demo_main).
PLC_APP_LIBS := $(DEMO_LIB) $(PLC_APP_LIBS)
$(PLC_BIN) $(PLC_INSTALL_DIR)/plc: $(DEMO_LIB)

# The tests run the plc binary (emulated, deterministic); they link robot/ for the figures they
# predict from MODEL.md (test_demo_param_ff.c).
$(BUILD)/tests/demo/test_%: tests/demo/test_%.c $(PLC_BIN) $(ROBOT_LIB) $(GENERATED_LIB) \
    | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(ROBOT_LIB) $(GENERATED_LIB) -lcmocka \
	    $(ROBOT_LDLIBS) $(GENERATED_LDLIBS) -lm
