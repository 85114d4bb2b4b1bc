# plant.mk -- libtwin_plant.a, the twin's simulated robot (robot_plant.[ch]: the reduced
# model integrated by SUNDIALS ARKODE or CVODE, plant_vector.[ch] the vector kernels they
# call each step, its "true robot" file plant.params), its tests
# (tests/twin/test_plant_*.c) and its benchmark (`make bench`, target bench-plant).
TWIN_PLANT_SRC := twin/robot_plant.c twin/robot_plant_params.c \
                  twin/plant_vector.c
TWIN_PLANT_OBJ := $(TWIN_PLANT_SRC:%.c=$(BUILD)/obj/%.o)
TWIN_PLANT_LIB := $(BUILD)/lib/libtwin_plant.a
# Link needs: libtwin_plant.a calls libparams.a, librobot.a, libgenerated.a (link them
# after this one), SUNDIALS ARKODE and CVODE with the serial vector and the dense matrix
# and linear solver (Debian libsundials-dev 6.4), libinih and libm.
TWIN_PLANT_LDLIBS = -lsundials_arkode -lsundials_cvode -lsundials_nvecserial \
                    -lsundials_sunmatrixdense -lsundials_sunlinsoldense -linih -lm
LIBS += $(TWIN_PLANT_LIB)

$(TWIN_PLANT_LIB): $(TWIN_PLANT_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# The plant's tests and bench link the plant and what it calls. More specific than
# $(BUILD)/tests/% of tests/tests.mk (a shorter stem), so this rule wins for them.
TWIN_PLANT_TEST_LIBS = $(TWIN_PLANT_LIB) $(PARAMS_LIB) $(ROBOT_LIB) $(GENERATED_LIB)
TWIN_PLANT_TEST_LDLIBS = $(TWIN_PLANT_LDLIBS) $(PARAMS_LDLIBS) $(ROBOT_LDLIBS) $(GENERATED_LDLIBS)
$(BUILD)/tests/twin/test_plant_%: tests/twin/test_plant_%.c $(TWIN_PLANT_TEST_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TWIN_PLANT_TEST_LIBS) -lcmocka \
	    $(TWIN_PLANT_TEST_LDLIBS)

PLANT_BENCH := $(BUILD)/bench/bench_plant
$(PLANT_BENCH): tests/twin/bench_plant.c $(TWIN_PLANT_TEST_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TWIN_PLANT_TEST_LIBS) \
	    $(TWIN_PLANT_TEST_LDLIBS)

# Host time (noisy on a shared machine), then instructions per step (callgrind, collection
# on plant_step only: independent of the load).
.PHONY: bench-plant
bench-plant: $(SETUP) $(PLANT_BENCH)
	$(PLANT_BENCH)
	@for s in $$($(PLANT_BENCH) --list); do \
	    n=2000; \
	    ir=$$(valgrind --tool=callgrind --callgrind-out-file=/dev/null \
	          --toggle-collect=plant_step $(PLANT_BENCH) $$s $$n 2>&1 >/dev/null | \
	          sed -n 's/.*Collected : \([0-9]*\).*/\1/p' | tail -1); \
	    echo "bench_plant: $$s: $$((ir / n)) instructions per plant_step (callgrind, $$n steps)"; \
	done

BENCH_TARGETS += bench-plant

# The closed loop (application + twin) during the 9.6 moves: emulated s per host s and
# callgrind instructions per bus cycle, the ERK against the former CVODE plant.
.PHONY: bench-closed-loop
bench-closed-loop: $(SETUP) $(BUILD)/bin/plc
	twin/bench_closed_loop.sh $(BUILD)/bin/plc

BENCH_TARGETS += bench-closed-loop

# The convergence test of the twin's plant integrator needs the 9.6 moves of libtestsupport
# as well as the twin (an explicit rule: it wins over twin.mk's pattern; the libraries named
# by file, as twin.mk and support.mk are read after this fragment).
$(BUILD)/tests/twin/test_twin_plant_convergence: tests/twin/test_twin_plant_convergence.c \
        $(BUILD)/lib/libtestsupport.a $(BUILD)/lib/libtwin.a $(BUILD)/lib/libtwin_drive.a \
        $(TWIN_PLANT_LIB) $(BUILD)/lib/libdrive.a $(PLC_LIB) $(BUILD)/lib/libparams.a $(BUILD)/lib/librobot.a \
        $(BUILD)/lib/libgenerated.a | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(TEST_SUPPORT_LIB) $(TWIN_TEST_LIBS) \
	    -lcmocka $(TEST_LDLIBS) $(TWIN_TEST_LDLIBS)
