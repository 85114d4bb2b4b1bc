# params.mk -- libparams.a, parameter sets from outside the cyclic code: the INI parameter
# file (read and written atomically, through libinih) and the validator every set passes
# before it is put in force. Non-cyclic: file I/O, text messages, ~7 ms per validation.
PARAMS_SRC := $(wildcard params/*.c)
PARAMS_OBJ := $(PARAMS_SRC:%.c=$(BUILD)/obj/%.o)
PARAMS_LIB := $(BUILD)/lib/libparams.a
# Link needs: libparams.a calls librobot.a (link it after this one) and libinih.
PARAMS_LDLIBS = -linih
LIBS += $(PARAMS_LIB)

# The folder too: a source removed from it must leave the archive.
$(PARAMS_LIB): $(PARAMS_OBJ) params
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $(filter %.o,$^)
