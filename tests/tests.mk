# tests.mk -- every tests/<area>/test_*.c is one cmocka program, linked against all the
# project's libraries; tests/run_tests.sh runs them and the pytest suites.
TEST_SRC  := $(wildcard tests/*/test_*.c)
TEST_BINS := $(TEST_SRC:%.c=$(BUILD)/%)
# Extra libraries some tests need (SUNDIALS, ...); parts append.
TEST_LDLIBS += -lcmocka -linih -lpthread

$(BUILD)/tests/%: tests/%.c $(LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -o $@ $< -Wl,--start-group $(LIBS) -Wl,--end-group $(TEST_LDLIBS) $(LDLIBS_BASE)
