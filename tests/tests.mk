# tests.mk -- every tests/<area>/test_*.c is one cmocka program, linked against the
# project's libraries (each before the ones it calls); tests/run_tests.sh runs them and
# the pytest suites.
TEST_SRC  := $(wildcard tests/*/test_*.c)
TEST_BINS := $(TEST_SRC:%.c=$(BUILD)/%)
TEST_LIBS = $(TEST_SUPPORT_LIB) $(SERVICES_LIB) $(TASKS_LIB) $(DRIVE_LIB) $(PARAMS_LIB) $(ROBOT_LIB) $(GENERATED_LIB) $(PLC_LIB)
TEST_LDLIBS = -lcmocka $(TEST_SUPPORT_LDLIBS) $(TASKS_LDLIBS) $(PARAMS_LDLIBS) $(ROBOT_LDLIBS) \
              $(GENERATED_LDLIBS) $(SERVICES_LDLIBS) $(PLC_LDLIBS)

$(BUILD)/tests/%: tests/%.c $(TEST_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TEST_LIBS) $(TEST_LDLIBS)

# The committed copy of MODEL.md's vectors (tests/cli/model-vectors.json, what the tests
# read on a clone without the spec folder) must equal the spec's file wherever that sits
# beside the repository: `make check-vectors`, run by `make test`, fails when ../shared is
# there and differs (copy the spec's file over the copy), and says so when it is absent.
SHARED_VECTORS ?= ../shared/vectors/model-vectors.json
VECTORS_COPY := tests/cli/model-vectors.json
.PHONY: check-vectors
check-vectors:
	@if [ ! -f $(SHARED_VECTORS) ]; then \
	    echo "check-vectors: no $(SHARED_VECTORS) beside the repository: $(VECTORS_COPY) is the only copy"; \
	elif cmp -s $(SHARED_VECTORS) $(VECTORS_COPY); then \
	    echo "check-vectors: $(VECTORS_COPY) equals $(SHARED_VECTORS)"; \
	else \
	    echo "check-vectors: $(VECTORS_COPY) differs from $(SHARED_VECTORS): copy the spec's file over it" >&2; \
	    exit 1; \
	fi
