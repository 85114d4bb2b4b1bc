# boundaries.mk -- the module boundaries (docs/boundaries.md), enforced:
#  - `make check-boundaries` (run by `make test`): every project #include against the
#    matrix mk/boundaries.txt, and nm -u of the cyclic robot library with the generated
#    code: no SUNDIALS, libinih, stdio, heap or blocking call (mk/check_boundaries.sh);
#  - tasks/*.c (the PLC programs) compile with an include root that holds only the PLC's
#    application headers, robot/, generated/, common/, drive/ (the drive frame) and tasks/ itself
#    (the motion library): $(TASKS_INCLUDE_ROOT), symlinks staged under $(BUILD), and no
#    -I. (a program that includes anything else does not compile). tasks/motion/*.c too.
TASKS_INCLUDE_ROOT := $(BUILD)/include/tasks
TASKS_API_HEADERS := $(wildcard plc_runtime/plc_api.h plc_runtime/plc_types.h plc_runtime/plc_app.h \
                                 params/param_validate.h)
TASKS_INCLUDE_STAMP := $(TASKS_INCLUDE_ROOT)/.stamp
TASKS_DEFINES ?= -D_POSIX_C_SOURCE=200809L
TASKS_CPPFLAGS = $(TASKS_DEFINES) -I$(TASKS_INCLUDE_ROOT)

$(TASKS_INCLUDE_STAMP): $(TASKS_API_HEADERS) mk/boundaries.mk
	rm -rf $(TASKS_INCLUDE_ROOT)
	mkdir -p $(TASKS_INCLUDE_ROOT)/plc_runtime $(TASKS_INCLUDE_ROOT)/params
	for h in $(TASKS_API_HEADERS); do ln -s "$(CURDIR)/$$h" $(TASKS_INCLUDE_ROOT)/$$h; done
	ln -s "$(CURDIR)/robot" $(TASKS_INCLUDE_ROOT)/robot
	ln -s "$(CURDIR)/generated" $(TASKS_INCLUDE_ROOT)/generated
	ln -s "$(CURDIR)/common" $(TASKS_INCLUDE_ROOT)/common
	ln -s "$(CURDIR)/drive" $(TASKS_INCLUDE_ROOT)/drive
	ln -s "$(CURDIR)/tasks" $(TASKS_INCLUDE_ROOT)/tasks
	@touch $@

# More specific than $(BUILD)/obj/%.o, so it wins for every tasks/ object.
$(BUILD)/obj/tasks/%.o: tasks/%.c | $(TASKS_INCLUDE_STAMP) $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(TASKS_CPPFLAGS) $(ALL_CFLAGS) -c $< -o $@

.PHONY: check-boundaries tasks-include-root print-tasks-cppflags
check-boundaries: $(ROBOT_LIB) $(GENERATED_LIB) $(TASKS_INCLUDE_STAMP)
	./mk/check_boundaries.sh includes .
	./mk/check_boundaries.sh symbols $(ROBOT_LIB) $(GENERATED_LIB)

tasks-include-root: $(TASKS_INCLUDE_STAMP)

# For tests/build: the flags a tasks/ object is compiled with.
print-tasks-cppflags:
	@echo $(TASKS_CPPFLAGS)
