# codegen.mk -- `make codegen`: regenerates generated/ from the symbolic model
# (codegen/generate.py in the project's .venv). The output is committed; a pytest
# (tests/codegen) regenerates into a temporary folder and compares bytes, and
# generated/generated.mk refuses to build a generated/ older than its inputs.
.PHONY: codegen
codegen: $(SETUP_VENV)
	$(VENV_PY) codegen/generate.py --out generated

# `make bench`: instructions per call of the generated models under valgrind callgrind
# (tests/bench/bench_models.c holds one row per model; tests/bench/bench.sh prints the table).
BENCH_BIN := $(BUILD)/bench/bench_models
BENCH_TARGETS += bench-models

$(BENCH_BIN): tests/bench/bench_models.c $(ROBOT_LIB) $(GENERATED_LIB) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(ROBOT_LIB) $(GENERATED_LIB) $(ROBOT_LDLIBS) $(GENERATED_LDLIBS)

.PHONY: bench-models
bench-models: $(BENCH_BIN)
	./tests/bench/bench.sh $(BENCH_BIN)
