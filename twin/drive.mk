# drive.mk -- libtwin_drive.a, the simulated ACOPOS drive of the digital twin and its parameter
# table (twin/acopos_drive.c, drive_params.c); the twin (twin.mk) links it. Not cyclic
# PLC code (the outside world), but acopos_sample is bounded and allocation-free all the same.
TWIN_DRIVE_SRC := twin/acopos_drive.c twin/drive_params.c
TWIN_DRIVE_OBJ := $(TWIN_DRIVE_SRC:%.c=$(BUILD)/obj/%.o)
TWIN_DRIVE_LIB := $(BUILD)/lib/libtwin_drive.a
# Link needs: libinih (the parameter file) and libm; no other project library.
TWIN_DRIVE_LDLIBS = -linih -lm
LIBS += $(TWIN_DRIVE_LIB)

$(TWIN_DRIVE_LIB): $(TWIN_DRIVE_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $(filter %.o,$^)

# The drive's tests (tests/twin/test_acopos_*.c, test_drive_params.c) link it after the test
# libraries of tests/tests.mk.
TWIN_DRIVE_TESTS := $(patsubst %.c,$(BUILD)/%,$(wildcard tests/twin/test_acopos_*.c tests/twin/test_drive_params.c))
$(TWIN_DRIVE_TESTS): $(TWIN_DRIVE_LIB)
$(TWIN_DRIVE_TESTS): TEST_LIBS += $(TWIN_DRIVE_LIB)
$(TWIN_DRIVE_TESTS): TEST_LDLIBS += $(TWIN_DRIVE_LDLIBS)
