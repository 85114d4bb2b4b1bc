# sanitize.mk -- `make test-sanitize`: the whole C and pytest suite again, built with
# AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer) into $(BUILD)-asan, and the
# process-image and real-time tests built with ThreadSanitizer into $(BUILD)-tsan. Every
# finding stops its program (-fno-sanitize-recover=all, halt_on_error), so it fails the run.
SAN_BUILD_ASAN = $(BUILD)-asan
SAN_BUILD_TSAN = $(BUILD)-tsan
# -O1: the sanitizers' usual level (fast enough, frame pointers for the reports). GCC leaves
# float-cast-overflow (a double too large for its integer) out of "undefined": named here.
SAN_ASAN_CFLAGS = -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,float-cast-overflow \
                  -fno-sanitize-recover=all
SAN_TSAN_CFLAGS = -O1 -g -fno-omit-frame-pointer -fsanitize=thread -fno-sanitize-recover=all \
                  -Wno-error=tsan
# The programs whose threads share memory: the process image, the API, the forces' hand-over,
# the real-time scheduler (the emulated scheduler is single-threaded), the clients' snapshot,
# hand-over wait and per-cycle record, and the plc executable's real-time runs and stop
# signals (test_plc_cli runs $(SAN_BUILD_TSAN)/bin/plc).
SAN_TSAN_TESTS = tests/plc_runtime/test_plc_image tests/plc_runtime/test_plc_api \
                 tests/plc_runtime/test_plc_force tests/plc_runtime/test_plc_rt \
                 tests/plc_runtime/test_plc_cli tests/plc_runtime/test_plc_client_read \
                 tests/plc_runtime/test_plc_record
SAN_ENV = ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1 \
          UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
          TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$(CURDIR)/tests/tsan.supp

.PHONY: test-sanitize test-asan test-tsan
# One after the other (never in parallel): the real-time tests of both take the same lock.
test-sanitize: $(SETUP)
	$(MAKE) --no-print-directory test-asan
	$(MAKE) --no-print-directory test-tsan

test-asan: $(SETUP)
	$(SAN_ENV) $(MAKE) --no-print-directory BUILD=$(SAN_BUILD_ASAN) CFLAGS="$(SAN_ASAN_CFLAGS)" test

# CFLAGS in the environment: test_plc_cli's `make plc-install` builds into the same folder
# and must compile with the same sanitizer.
test-tsan: $(SETUP)
	$(MAKE) --no-print-directory BUILD=$(SAN_BUILD_TSAN) CFLAGS="$(SAN_TSAN_CFLAGS)" \
	    $(SAN_BUILD_TSAN)/bin/plc $(SAN_TSAN_TESTS:%=$(SAN_BUILD_TSAN)/%)
	$(SAN_ENV) BUILD=$(SAN_BUILD_TSAN) CFLAGS="$(SAN_TSAN_CFLAGS)" \
	    ./tests/sanitize.sh $(SAN_TSAN_TESTS:%=$(SAN_BUILD_TSAN)/%)

.PHONY: clean-sanitize
clean: clean-sanitize
clean-sanitize:
	rm -rf $(SAN_BUILD_ASAN) $(SAN_BUILD_TSAN) $(FUZZ_BUILD)
