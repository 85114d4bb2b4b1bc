# tests.mk -- every tests/<area>/test_*.c is one cmocka program, linked against the
# project's libraries (each before the ones it calls); tests/run_tests.sh runs them and
# the pytest suites.
TEST_SRC  := $(wildcard tests/*/test_*.c)
TEST_BINS := $(TEST_SRC:%.c=$(BUILD)/%)
TEST_LIBS = $(TEST_SUPPORT_LIB) $(PARAMS_LIB) $(ROBOT_LIB) $(GENERATED_LIB) $(PLC_LIB)
TEST_LDLIBS = -lcmocka $(TEST_SUPPORT_LDLIBS) $(PARAMS_LDLIBS) $(ROBOT_LDLIBS) \
              $(GENERATED_LDLIBS) $(PLC_LDLIBS)

$(BUILD)/tests/%: tests/%.c $(TEST_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TEST_LIBS) $(TEST_LDLIBS)
