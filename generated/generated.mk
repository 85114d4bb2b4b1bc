# generated.mk -- the C that codegen/ emits (never edited by hand) becomes
# $(BUILD)/lib/libgenerated.a, linked into the tests and the delta tool. These objects are
# also held to -pedantic, as the issue asks of generated code.
GENERATED_SRC := $(wildcard generated/*.c)
GENERATED_OBJ := $(GENERATED_SRC:%.c=$(BUILD)/obj/%.o)
GENERATED_LIB := $(BUILD)/lib/libgenerated.a
LIBS += $(GENERATED_LIB)
# Link needs: libgenerated.a calls libm only (math.h).
GENERATED_LDLIBS = -lm

$(GENERATED_OBJ): CSTD = -std=c99 -pedantic

$(GENERATED_LIB): $(GENERATED_OBJ) generated
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $(filter %.o,$^)
