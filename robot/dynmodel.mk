# dynmodel.mk -- what the dynamic models (robot/dynmodel.c, robot/ida_reference.c) add to
# the build: the SUNDIALS IDA libraries for the tests that use the reference solver, the
# figures program (`make figures`: models 1 and 2 against the exact model and IDA) and the
# benchmark. Included after tests/tests.mk so that $(LIBS) is complete here.
SUNDIALS_LDLIBS = -lsundials_ida -lsundials_nvecserial -lsundials_sunmatrixdense \
                  -lsundials_sunlinsoldense
TEST_LDLIBS += $(SUNDIALS_LDLIBS)

DYNMODEL_FIGURES := $(BUILD)/bench/dynmodel_figures
DYNMODEL_BENCH := $(BUILD)/bench/bench_dynmodel

$(DYNMODEL_FIGURES) $(DYNMODEL_BENCH): $(BUILD)/bench/%: tests/bench/%.c $(LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) -o $@ $< -Wl,--start-group $(LIBS) -Wl,--end-group $(SUNDIALS_LDLIBS) $(LDLIBS_BASE)

.PHONY: figures bench-dynmodel
figures: $(SETUP) $(DYNMODEL_FIGURES)
	$(DYNMODEL_FIGURES)

bench-dynmodel: $(SETUP) $(DYNMODEL_BENCH)
	./tests/bench/bench_dynmodel.sh $(DYNMODEL_BENCH)

BENCH_TARGETS += bench-dynmodel
