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

# A stale generated/ stops the build: codegen/generate.py writes the sha256 of each of its
# inputs into generated/delta_sources.sha256 (the same patterns, byte order); here
# `sha256sum` over the inputs must reproduce that file exactly (milliseconds, no Python),
# before any generated object is compiled. `make codegen` brings it up to date.
CODEGEN_INPUTS := $(sort $(wildcard codegen/*.py codegen/*/*.py codegen/robot_param.schema \
                                    codegen/requirements.txt))
GENERATED_SOURCES := generated/delta_sources.sha256

.PHONY: generated-fresh
generated-fresh:
	@sha256sum $(CODEGEN_INPUTS) | cmp -s - $(GENERATED_SOURCES) || { \
	  echo "generated/ is stale: codegen inputs changed since the last \`make codegen\`; run make codegen" >&2; \
	  if [ -f $(GENERATED_SOURCES) ]; then \
	    sha256sum $(CODEGEN_INPUTS) | awk 'NR == FNR { old[$$2] = $$1; next } \
	      { seen[$$2] = 1; if (!($$2 in old)) print "  new input: " $$2; \
	        else if (old[$$2] != $$1) print "  changed: " $$2 } \
	      END { for (f in old) if (!(f in seen)) print "  removed: " f }' $(GENERATED_SOURCES) - >&2; \
	  else echo "  $(GENERATED_SOURCES) is missing" >&2; fi; \
	  exit 1; }

$(GENERATED_OBJ): | generated-fresh
