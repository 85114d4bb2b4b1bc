# twin.mk -- libtwin.a, the digital twin's composition (twin.c: the bus, four drives, the
# plant; the I/O driver "twin") and the plc binary's driver hook (twin_app.c), linked into
# $(BUILD)/bin/plc. Included after drive.mk and plant.mk (it links their libraries) and after
# plc_runtime.mk (it adds itself to the plc binary's link).
TWIN_SRC := twin/twin.c twin/sync_stop.c twin/twin_app.c
TWIN_OBJ := $(TWIN_SRC:%.c=$(BUILD)/obj/%.o)
TWIN_LIB := $(BUILD)/lib/libtwin.a
LIBS += $(TWIN_LIB)
# Link needs: libtwin.a calls the drive and the plant (and through the plant params/,
# robot/, generated/: SUNDIALS CVODE, libinih, libm), the drive frame's descriptors and bus
# variable names (libdrive.a) and libplc.a's driver interface (plc_io_*), linked after it.
TWIN_LIBS = $(TWIN_LIB) $(TWIN_DRIVE_LIB) $(TWIN_PLANT_LIB) $(DRIVE_LIB) $(PARAMS_LIB) \
            $(ROBOT_LIB) $(GENERATED_LIB)
TWIN_LDLIBS = $(TWIN_DRIVE_LDLIBS) $(TWIN_PLANT_LDLIBS) $(PARAMS_LDLIBS) $(ROBOT_LDLIBS) \
              $(GENERATED_LDLIBS)

# The drive table the twin reads without a drive_params option: the source tree's.
$(BUILD)/obj/twin/twin.o: CPPFLAGS += \
    -DTWIN_DEFAULT_DRIVE_PARAMS='"$(CURDIR)/twin/acopos.params"'

$(TWIN_LIB): $(TWIN_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# Into the plc binary (its recipe expands PLC_APP_LIBS / PLC_APP_LDLIBS when it runs).
PLC_APP_LIBS += $(TWIN_LIBS)
# The subcommands `plc demo` and `plc experiment` (twin_commands.c): an object of the binary,
# not of libtwin, as it calls the demo's and the experiments' libraries.
PLC_APP_OBJS += $(BUILD)/obj/twin/twin_commands.o
$(PLC_BIN) $(PLC_INSTALL_DIR)/plc: $(BUILD)/obj/twin/twin_commands.o
PLC_APP_LDLIBS += $(TWIN_LDLIBS)
$(PLC_BIN) $(PLC_INSTALL_DIR)/plc: $(TWIN_LIBS)

# The twin's tests: tests/twin/test_twin_*.c, with the twin, the runtime and what they call.
TWIN_TEST_LIBS = $(TWIN_LIBS) $(PLC_LIB)
TWIN_TEST_LDLIBS = $(TWIN_LDLIBS) $(PLC_LDLIBS)
$(BUILD)/tests/twin/test_twin_%: tests/twin/test_twin_%.c $(TWIN_TEST_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TWIN_TEST_LIBS) -lcmocka \
	    $(TWIN_TEST_LDLIBS)

# make bench: the twin's cost per bus cycle (host us, and callgrind instructions of
# twin_bus_cycle per bus cycle) and a real-time run of four axes (TWIN_RT_SECONDS).
TWIN_BENCH := $(BUILD)/bench/bench_twin
TWIN_RT_BENCH := $(BUILD)/bench/bench_twin_rt
TWIN_RT_SECONDS ?= 60
$(TWIN_BENCH) $(TWIN_RT_BENCH): $(BUILD)/bench/%: tests/twin/%.c $(TWIN_TEST_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TWIN_TEST_LIBS) $(TWIN_TEST_LDLIBS)
.PHONY: bench-twin bench-twin-rt
bench-twin: $(SETUP) $(TWIN_BENCH)
	twin/bench_twin.sh $(TWIN_BENCH)
bench-twin-rt: $(SETUP) $(TWIN_RT_BENCH)
	-$(TWIN_RT_BENCH) $(TWIN_RT_SECONDS) 2>&1 | grep -v 'CYCLE-TIME VIOLATION'
	-$(TWIN_RT_BENCH) $(TWIN_RT_SECONDS) noio 2>&1 | grep -v 'CYCLE-TIME VIOLATION'
BENCH_TARGETS += bench-twin bench-twin-rt
