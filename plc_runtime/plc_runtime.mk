# plc_runtime.mk -- the soft-PLC runtime: libplc.a (task classes, schedulers, profiler,
# trace), the executable $(BUILD)/bin/plc, its benchmark and its installation.
PLC_SRC := $(filter-out plc_runtime/plc_main.c,$(wildcard plc_runtime/*.c))
PLC_OBJ := $(PLC_SRC:%.c=$(BUILD)/obj/%.o)
PLC_LIB := $(BUILD)/lib/libplc.a
PLC_BIN := $(BUILD)/bin/plc
LIBS += $(PLC_LIB)
BINS += $(PLC_BIN)

# Link needs: libplc.a calls POSIX threads, libinih (the task-table reader) and libm.
PLC_LDLIBS = -lpthread -linih -lm
# The application (tasks/tasks.mk, included before this file): PLC_APP_OBJS, the objects
# that define plc_app_register() (plc_runtime/plc_app.h), PLC_APP_LIBS its archives,
# PLC_APP_LDLIBS their link needs, and PLC_APP_CONFIG / PLC_DEFAULT_CONFIG its task table
# in the source tree.
PLC_APP_OBJS ?=
PLC_APP_LIBS ?=
PLC_APP_LDLIBS ?=

$(PLC_LIB): $(PLC_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# plc reads the task table at a path fixed when plc_main.c is compiled (PLC_DEFAULT_CONFIG;
# $PLC_CONFIG and --config override it). A stamp file holding the path recompiles
# plc_main.c when the path changes: it is rewritten only then.
PLC_MAIN_OBJ := $(BUILD)/obj/plc_runtime/plc_main.o
$(PLC_MAIN_OBJ): CPPFLAGS += -DPLC_DEFAULT_CONFIG='"$(PLC_DEFAULT_CONFIG)"'
$(PLC_MAIN_OBJ): $(BUILD)/obj/plc_runtime/plc_main.config-path
$(BUILD)/obj/plc_runtime/plc_main.config-path: plc-path-force
	@mkdir -p $(@D)
	@[ "$$(cat $@ 2>/dev/null)" = '$(PLC_DEFAULT_CONFIG)' ] || echo '$(PLC_DEFAULT_CONFIG)' > $@
.PHONY: plc-path-force

$(PLC_BIN): $(PLC_MAIN_OBJ) $(PLC_APP_OBJS) $(PLC_LIB) $(PLC_APP_LIBS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $(PLC_MAIN_OBJ) $(PLC_APP_OBJS) \
	    $(PLC_APP_LIBS) $(PLC_LIB) $(PLC_APP_LDLIBS) $(PLC_LDLIBS)

# make bench: cyclictest vs class #1, and the emulation speed (PLC_BENCH_SECONDS per run).
PLC_BENCH_SECONDS ?= 5
PLC_BENCH_ROUNDS ?= 4
BENCH_TARGETS += plc-bench
.PHONY: plc-bench
plc-bench: $(PLC_BIN)
	plc_runtime/bench/bench.sh $(PLC_BIN) $(PLC_BENCH_SECONDS) $(PLC_BENCH_ROUNDS)

# make bench: the whole application in real time with the twin, commanded through its moves
# (cyclictest, then tests/twin/bench_app_rt.c, each PLC_APP_BENCH_SECONDS), and the closed
# loop's emulated speed (plc_runtime/bench/bench_app.sh). The libraries by path: their
# fragments are read after this one.
PLC_APP_BENCH_SECONDS ?= 60
APP_RT_BENCH := $(BUILD)/bench/bench_app_rt
APP_RT_BENCH_LIBS = $(BUILD)/lib/libservices.a $(BUILD)/lib/libtasks.a $(BUILD)/lib/libtwin.a \
                    $(BUILD)/lib/libtwin_drive.a \
                    $(BUILD)/lib/libtwin_plant.a $(BUILD)/lib/libdrive.a $(BUILD)/lib/libparams.a $(BUILD)/lib/librobot.a \
                    $(BUILD)/lib/libgenerated.a $(PLC_LIB)
$(APP_RT_BENCH): tests/twin/bench_app_rt.c $(APP_RT_BENCH_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(APP_RT_BENCH_LIBS) $(PLC_APP_LDLIBS) \
	    $(PLC_LDLIBS)
BENCH_TARGETS += bench-app-rt
.PHONY: bench-app-rt
bench-app-rt: $(PLC_BIN) $(APP_RT_BENCH)
	plc_runtime/bench/bench_app.sh $(PLC_BIN) $(APP_RT_BENCH) $(PLC_APP_BENCH_SECONDS)

# make bench: what the per-cycle record (plc_client_record_open) costs class #1: real-time
# runs without and with it, alternating (RECORD_BENCH_SECONDS each, RECORD_BENCH_ROUNDS
# pairs), and callgrind's instructions per hand-over; the figures are in docs/ring.md.
RECORD_BENCH_SECONDS ?= 5
RECORD_BENCH_ROUNDS ?= 4
RECORD_BENCH := $(BUILD)/bench/bench_record
$(RECORD_BENCH): tests/plc_runtime/bench_record.c $(PLC_LIB) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(PLC_LIB) $(PLC_LDLIBS)
BENCH_TARGETS += bench-record
.PHONY: bench-record
bench-record: $(RECORD_BENCH)
	plc_runtime/bench/bench_record.sh $(RECORD_BENCH) $(RECORD_BENCH_SECONDS) $(RECORD_BENCH_ROUNDS)

# make install PREFIX=... [DESTDIR=...]: the binary, the application's task table
# (PLC_APP_CONFIG as $(SYSCONFDIR)/plc/plc.cfg, an existing one kept), the twin's drive table
# and plant file ($(SYSCONFDIR)/plc/acopos.params, plant.params, existing ones kept), the
# example load configuration, the README and a systemd unit. The installed plc is linked
# apart: its plc_main.c compiled with the installed table as PLC_DEFAULT_CONFIG, and its own
# objects of the twin, the demo and the experiments compiled with the installed files as
# their defaults, linked before the libraries (whose members with the source tree's paths
# are then never pulled in), so it needs nothing of the source tree.
SYSCONFDIR ?= $(PREFIX)/etc
PLC_DOCDIR ?= $(PREFIX)/share/doc/plc
PLC_UNITDIR ?= $(PREFIX)/lib/systemd/system
PLC_INSTALL_CONFIG = $(SYSCONFDIR)/plc/plc.cfg
PLC_INSTALL_DIR := $(BUILD)/install
$(PLC_INSTALL_DIR)/plc_main.config-path: plc-path-force
	@mkdir -p $(@D)
	@[ "$$(cat $@ 2>/dev/null)" = '$(PLC_INSTALL_CONFIG)' ] || echo '$(PLC_INSTALL_CONFIG)' > $@
$(PLC_INSTALL_DIR)/plc_main.o: plc_runtime/plc_main.c $(PLC_INSTALL_DIR)/plc_main.config-path | $(SETUP_DEB)
	$(CC) $(CPPFLAGS) -DPLC_DEFAULT_CONFIG='"$(PLC_INSTALL_CONFIG)"' $(ALL_CFLAGS) -c $< -o $@
PLC_INSTALL_DRIVE_PARAMS = $(SYSCONFDIR)/plc/acopos.params
PLC_INSTALL_PLANT = $(SYSCONFDIR)/plc/plant.params
PLC_INSTALL_DEFAULTS = -DTWIN_DEFAULT_DRIVE_PARAMS='"$(PLC_INSTALL_DRIVE_PARAMS)"' \
    -DTWIN_DEFAULT_PLANT='"$(PLC_INSTALL_PLANT)"' -DDEMO_DEFAULT_CONFIG='"$(PLC_INSTALL_CONFIG)"' \
    -DEXPER_DEFAULT_DRIVE_PARAMS='"$(PLC_INSTALL_DRIVE_PARAMS)"'
PLC_INSTALL_OBJS = $(PLC_INSTALL_DIR)/twin.o $(PLC_INSTALL_DIR)/demo_run.o \
                   $(PLC_INSTALL_DIR)/exper_cli.o
# Every path derives from SYSCONFDIR, as the table's: the same stamp rebuilds them.
PLC_INSTALL_COMPILE = $(CC) $(CPPFLAGS) $(PLC_INSTALL_DEFAULTS) $(ALL_CFLAGS) -c $< -o $@
$(PLC_INSTALL_DIR)/twin.o: twin/twin.c $(PLC_INSTALL_DIR)/plc_main.config-path | $(SETUP_DEB)
	$(PLC_INSTALL_COMPILE)
$(PLC_INSTALL_DIR)/demo_run.o: twin/demo/demo_run.c \
                               $(PLC_INSTALL_DIR)/plc_main.config-path | $(SETUP_DEB)
	$(PLC_INSTALL_COMPILE)
$(PLC_INSTALL_DIR)/exper_cli.o: twin/experiments/exper_cli.c \
                                $(PLC_INSTALL_DIR)/plc_main.config-path | $(SETUP_DEB)
	$(PLC_INSTALL_COMPILE)
$(PLC_INSTALL_DIR)/plc: $(PLC_INSTALL_DIR)/plc_main.o $(PLC_INSTALL_OBJS) $(PLC_APP_OBJS) $(PLC_LIB) \
                        $(PLC_APP_LIBS)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(PLC_INSTALL_OBJS) $(PLC_APP_OBJS) \
	    $(PLC_APP_LIBS) $(PLC_LIB) $(PLC_APP_LDLIBS) $(PLC_LDLIBS)
install: plc-install
.PHONY: plc-install
plc-install: $(PLC_INSTALL_DIR)/plc
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(SYSCONFDIR)/plc $(DESTDIR)$(PLC_DOCDIR)/examples \
	    $(DESTDIR)$(PLC_UNITDIR)
	install -m 755 $(PLC_INSTALL_DIR)/plc $(DESTDIR)$(PREFIX)/bin/plc
	@if [ -e $(DESTDIR)$(PLC_INSTALL_CONFIG) ]; then \
	    echo "keeping existing $(DESTDIR)$(PLC_INSTALL_CONFIG)"; \
	else \
	    install -m 644 $(PLC_APP_CONFIG) $(DESTDIR)$(PLC_INSTALL_CONFIG); \
	    echo "installed the task table $(PLC_APP_CONFIG) as $(DESTDIR)$(PLC_INSTALL_CONFIG)"; \
	fi
	@for f in twin/acopos.params twin/plant.params; do \
	    to=$(DESTDIR)$(SYSCONFDIR)/plc/$$(basename $$f); \
	    if [ -e $$to ]; then echo "keeping existing $$to"; \
	    else install -m 644 $$f $$to && echo "installed the twin's $$f as $$to"; fi; \
	done
	install -m 644 plc_runtime/examples/load.cfg $(DESTDIR)$(PLC_DOCDIR)/examples/load.cfg
	install -m 644 plc_runtime/README.md $(DESTDIR)$(PLC_DOCDIR)/README.md
	sed -e 's|@BINDIR@|$(PREFIX)/bin|g' -e 's|@SYSCONFDIR@|$(SYSCONFDIR)|g' \
	    -e 's|@DOCDIR@|$(PLC_DOCDIR)|g' plc_runtime/plc.service.in \
	    > $(DESTDIR)$(PLC_UNITDIR)/plc.service
	@echo "installed $(DESTDIR)$(PLC_UNITDIR)/plc.service (systemctl daemon-reload && systemctl enable --now plc)"
