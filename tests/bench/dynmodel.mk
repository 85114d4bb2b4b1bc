# dynmodel.mk -- the dynamic models' figures program (`make figures`: models 1 and 2
# against the exact model and IDA) and their benchmark (`make bench`, target
# bench-dynmodel); both on the test support (IDA reference, reference moves).
DYNMODEL_FIGURES := $(BUILD)/bench/dynmodel_figures
DYNMODEL_BENCH := $(BUILD)/bench/bench_dynmodel
DYNMODEL_BENCH_LIBS = $(TEST_SUPPORT_LIB) $(ROBOT_LIB) $(GENERATED_LIB)
DYNMODEL_BENCH_LDLIBS = $(TEST_SUPPORT_LDLIBS) $(ROBOT_LDLIBS) $(GENERATED_LDLIBS)

$(DYNMODEL_FIGURES) $(DYNMODEL_BENCH): $(BUILD)/bench/%: tests/bench/%.c $(DYNMODEL_BENCH_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(DYNMODEL_BENCH_LIBS) $(DYNMODEL_BENCH_LDLIBS)

.PHONY: figures bench-dynmodel
figures: $(SETUP) $(DYNMODEL_FIGURES)
	$(DYNMODEL_FIGURES)

bench-dynmodel: $(SETUP) $(DYNMODEL_BENCH)
	./tests/bench/bench_dynmodel.sh $(DYNMODEL_BENCH)

BENCH_TARGETS += bench-dynmodel
