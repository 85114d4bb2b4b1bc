# soak.mk -- the soak of the whole application (tests/soak/, issue 10 item 7): the program
# $(BUILD)/bin/soak (the application and the twin on the emulated timeline, a seeded random
# operator, invariants every bus instant), `make soak` (SOAK_HOURS of virtual time, seed
# SOAK_SEED or the clock), and tests/soak/test_soak.c in `make test` (a few virtual minutes).
# Included after twin.mk (it links the twin's libraries).
SOAK_SRC := tests/soak/soak_run.c tests/soak/soak_check.c tests/soak/soak_gen.c tests/soak/soak_print.c \
            tests/soak/soak_stop.c \
            tests/soak/soak_heap.c
SOAK_OBJ := $(SOAK_SRC:%.c=$(BUILD)/obj/%.o)
SOAK_BIN := $(BUILD)/bin/soak
SOAK_TEST := $(BUILD)/tests/soak/test_soak
SOAK_LIBS = $(TEST_SUPPORT_LIB) $(TASKS_LIB) $(TWIN_TEST_LIBS)
SOAK_LDLIBS = $(TASKS_LDLIBS) $(TWIN_TEST_LDLIBS)
SOAK_HOURS ?= 1
SOAK_SEED ?=

$(BUILD)/obj/tests/soak/soak_run.o: CPPFLAGS += -DSOAK_DEFAULT_CONFIG='"$(CURDIR)/tasks/tasks.cfg"'

$(SOAK_BIN): tests/soak/soak_main.c $(SOAK_OBJ) $(SOAK_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(SOAK_OBJ) $(SOAK_LIBS) $(SOAK_LDLIBS)

$(SOAK_TEST): tests/soak/test_soak.c $(SOAK_OBJ) $(SOAK_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(SOAK_OBJ) $(SOAK_LIBS) -lcmocka \
	    $(SOAK_LDLIBS)

BINS += $(SOAK_BIN)

.PHONY: soak
soak: $(SETUP) $(SOAK_BIN)
	$(SOAK_BIN) --hours $(SOAK_HOURS) $(if $(SOAK_SEED),--seed $(SOAK_SEED))
