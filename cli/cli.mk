# cli.mk -- build/bin/delta, the engineers' command-line tool on the robot library.
CLI_SRC := $(wildcard cli/*.c)
CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
DELTA_BIN := $(BUILD)/bin/delta
BINS += $(DELTA_BIN)
# The libraries the tool links, each before the ones it calls, and their link needs.
DELTA_LIBS = $(PARAMS_LIB) $(ROBOT_LIB) $(GENERATED_LIB)
DELTA_LDLIBS = $(PARAMS_LDLIBS) $(ROBOT_LDLIBS) $(GENERATED_LDLIBS)

$(DELTA_BIN): $(CLI_OBJ) $(DELTA_LIBS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $(CLI_OBJ) $(DELTA_LIBS) $(DELTA_LDLIBS)
