# fuzz.mk -- fuzzing as a standing part of the project (tests/fuzz/fuzz_harness.h):
#  * `make test` replays the committed corpus tests/fuzz/corpus/<target>/ through
#    $(BUILD)/tests/fuzz/test_fuzz_replay (an ordinary cmocka program, built with $(CC));
#  * `make fuzz [FUZZ_SECONDS=60]` builds each target with clang's libFuzzer + ASan + UBSan
#    into $(BUILD)-fuzz and runs a campaign of FUZZ_SECONDS per target (tests/fuzz/fuzz.sh);
#    new inputs land in $(BUILD)-fuzz/corpus/<target>, crashes in $(BUILD)-fuzz/findings/.
FUZZ_TARGETS = param_file task_config cli_numbers
FUZZ_SRC = tests/fuzz/fuzz_common.c $(FUZZ_TARGETS:%=tests/fuzz/fuzz_%.c)
# cli_common.c is linked into delta, not into a library: the number parsing comes from it.
FUZZ_OBJ = $(FUZZ_SRC:%.c=$(BUILD)/obj/%.o) $(BUILD)/obj/cli/cli_common.o
FUZZ_REPLAY = $(BUILD)/tests/fuzz/test_fuzz_replay
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 60
FUZZ_BUILD = $(BUILD)-fuzz
FUZZ_CFLAGS = -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
              -fno-sanitize-recover=all

$(FUZZ_REPLAY): tests/fuzz/test_fuzz_replay.c $(FUZZ_OBJ) $(TEST_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(FUZZ_OBJ) $(TEST_LIBS) $(TEST_LDLIBS)

# One libFuzzer program per target (built inside the sub-make of `make fuzz`): the parsers'
# libraries, each before the ones it calls, and their link needs.
FUZZ_LIBS = $(PARAMS_LIB) $(ROBOT_LIB) $(GENERATED_LIB) $(PLC_LIB)
FUZZ_LDLIBS = $(PARAMS_LDLIBS) $(ROBOT_LDLIBS) $(GENERATED_LDLIBS) $(PLC_LDLIBS)
FUZZ_PROGRAMS = $(FUZZ_TARGETS:%=$(BUILD)/fuzz/fuzz_%)
$(FUZZ_PROGRAMS): $(BUILD)/fuzz/fuzz_%: tests/fuzz/libfuzzer_main.c $(FUZZ_OBJ) $(FUZZ_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -fsanitize=fuzzer -DFUZZ_ENTRY=fuzz_$* -o $@ $< \
	    $(FUZZ_OBJ) $(FUZZ_LIBS) $(FUZZ_LDLIBS)

.PHONY: fuzz fuzz-programs
fuzz-programs: $(FUZZ_PROGRAMS)

fuzz: $(SETUP)
	$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) CC=$(FUZZ_CC) CFLAGS="$(FUZZ_CFLAGS)" fuzz-programs
	./tests/fuzz/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)
