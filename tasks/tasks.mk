# tasks.mk -- the robot application (tasks/): its programs and the motion library
# (tasks/motion/), archived as libtasks.a for the tests and linked into $(BUILD)/bin/plc
# through PLC_APP_OBJS (plc_app.c defines plc_app_register), and its task table
# tasks/tasks.cfg (thesis Figure 8.1), the table `plc` reads without --config.
# Included before plc_runtime/plc_runtime.mk, which uses the variables set here. Every
# object compiles against the staged include root (mk/boundaries.mk).
TASKS_SRC := $(wildcard tasks/*.c tasks/motion/*.c)
TASKS_SRC += $(wildcard tasks/main/*.c)
TASKS_OBJ := $(TASKS_SRC:%.c=$(BUILD)/obj/%.o)
TASKS_LIB := $(BUILD)/lib/libtasks.a
LIBS += $(TASKS_LIB)
PLC_APP_OBJS += $(TASKS_OBJ)
# Link needs: the programs call the PLC API (libplc.a, linked after), the drive frame's
# descriptors (libdrive.a), the validator (params/: ParamCheck), robot/ and the generated
# code (AxisConfig reads robot_param_default), and libm.
TASKS_LDLIBS = -lm
PLC_APP_LIBS += $(DRIVE_LIB) $(PARAMS_LIB) $(ROBOT_LIB) $(GENERATED_LIB)
PLC_APP_LDLIBS += $(TASKS_LDLIBS) $(PARAMS_LDLIBS) $(ROBOT_LDLIBS) $(GENERATED_LDLIBS)

$(TASKS_LIB): $(TASKS_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# The task table: the source-tree file for the build tree's plc, the installed copy
# ($(SYSCONFDIR)/plc/plc.cfg, written by `make install`) for the installed plc.
PLC_APP_CONFIG := tasks/tasks.cfg
PLC_DEFAULT_CONFIG := $(CURDIR)/$(PLC_APP_CONFIG)

# make bench: instructions per bus cycle of the four Axis programs (tests/motion/bench_axis.c
# under the runtime against fake drives; callgrind). The libraries by path: their
# fragments are read after this one.
AXIS_BENCH := $(BUILD)/bench/bench_axis
AXIS_BENCH_LIBS = $(TASKS_LIB) $(DRIVE_LIB) $(PARAMS_LIB) $(BUILD)/lib/librobot.a $(BUILD)/lib/libgenerated.a $(BUILD)/lib/libplc.a
$(AXIS_BENCH): tests/motion/bench_axis.c $(AXIS_BENCH_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(AXIS_BENCH_LIBS) \
	    $(TASKS_LDLIBS) $(PARAMS_LDLIBS) $(ROBOT_LDLIBS) $(GENERATED_LDLIBS) $(PLC_LDLIBS)
.PHONY: bench-axis
bench-axis: $(AXIS_BENCH)
	./tests/motion/bench_axis.sh $(AXIS_BENCH)
BENCH_TARGETS += bench-axis

# Main1's closed-loop test against the twin (tests/main1/test_main1_twin.c) links the twin
# too (its libraries named by file: twin.mk is read after this fragment; every library it
# links is a prerequisite, or a changed robot/ would leave it stale for make bench-costs).
MAIN1_TWIN_TEST := $(BUILD)/tests/main1/test_main1_twin $(BUILD)/tests/main1/test_main1_safestop \
                   $(BUILD)/tests/main1/test_main1_rt_reset $(BUILD)/tests/main1/test_main1_syncstop \
                   $(BUILD)/tests/main1/test_main1_restore $(BUILD)/tests/main1/test_main1_stopmargin
$(MAIN1_TWIN_TEST): $(BUILD)/tests/main1/%: tests/main1/%.c $(BUILD)/lib/libservices.a \
                    $(TASKS_LIB) $(BUILD)/lib/libtwin.a \
                    $(DRIVE_LIB) \
                    $(BUILD)/lib/libtwin_drive.a $(BUILD)/lib/libtwin_plant.a \
                    $(BUILD)/lib/libparams.a $(BUILD)/lib/librobot.a $(BUILD)/lib/libgenerated.a \
                    $(BUILD)/lib/libplc.a | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TEST_SUPPORT_LIB) \
	    $(BUILD)/lib/libservices.a $(TASKS_LIB) $(TWIN_TEST_LIBS) $(TEST_LDLIBS) $(TWIN_TEST_LDLIBS)
