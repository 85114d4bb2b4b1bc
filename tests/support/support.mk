# support.mk -- libtestsupport.a, what the tests, the figures and the benchmarks share and
# the PLC never links: the SUNDIALS IDA reference solution of the dynamic models' DAE
# (allocates) and the thesis reference moves in joint space.
TEST_SUPPORT_SRC := $(wildcard tests/support/*.c)
TEST_SUPPORT_OBJ := $(TEST_SUPPORT_SRC:%.c=$(BUILD)/obj/%.o)
TEST_SUPPORT_LIB := $(BUILD)/lib/libtestsupport.a
# Link needs: libtestsupport.a calls librobot.a and libgenerated.a (link them after this
# one) and SUNDIALS IDA with its dense linear solver.
SUNDIALS_LDLIBS = -lsundials_ida -lsundials_nvecserial -lsundials_sunmatrixdense \
                  -lsundials_sunlinsoldense
TEST_SUPPORT_LDLIBS = $(SUNDIALS_LDLIBS) -lm
LIBS += $(TEST_SUPPORT_LIB)

# The folder too: a source removed from it must leave the archive.
$(TEST_SUPPORT_LIB): $(TEST_SUPPORT_OBJ) tests/support
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $(filter %.o,$^)
