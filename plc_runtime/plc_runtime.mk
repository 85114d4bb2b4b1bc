# plc_runtime.mk -- the soft-PLC runtime: libplc.a (task classes, schedulers, profiler,
# trace), the executable $(BUILD)/bin/plc, its benchmark and its installation.
PLC_SRC := $(filter-out plc_runtime/plc_main.c,$(wildcard plc_runtime/*.c))
PLC_OBJ := $(PLC_SRC:%.c=$(BUILD)/obj/%.o)
PLC_LIB := $(BUILD)/lib/libplc.a
PLC_BIN := $(BUILD)/bin/plc
LIBS += $(PLC_LIB)
BINS += $(PLC_BIN)

# Link needs: libplc.a calls POSIX threads (and libm).
PLC_LDLIBS = -lpthread -lm
# The application's objects (tasks/) that define plc_app_register(); appended by tasks.mk.
PLC_APP_OBJS ?=
PLC_APP_LIBS ?=
PLC_APP_LDLIBS ?=

$(PLC_LIB): $(PLC_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

$(PLC_BIN): $(BUILD)/obj/plc_runtime/plc_main.o $(PLC_APP_OBJS) $(PLC_LIB) $(PLC_APP_LIBS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $(BUILD)/obj/plc_runtime/plc_main.o $(PLC_APP_OBJS) \
	    $(PLC_LIB) $(PLC_APP_LIBS) $(PLC_APP_LDLIBS) $(PLC_LDLIBS)

# make bench: cyclictest vs class #1, and the emulation speed (PLC_BENCH_SECONDS per run).
PLC_BENCH_SECONDS ?= 5
PLC_BENCH_ROUNDS ?= 4
BENCH_TARGETS += plc-bench
.PHONY: plc-bench
plc-bench: $(PLC_BIN)
	plc_runtime/bench/bench.sh $(PLC_BIN) $(PLC_BENCH_SECONDS) $(PLC_BENCH_ROUNDS)

# make install PREFIX=... [DESTDIR=...]: the binary, the default configuration (Figure 8.1,
# written by `plc config`), the example load configuration, the README and a systemd unit.
SYSCONFDIR ?= $(PREFIX)/etc
PLC_DOCDIR ?= $(PREFIX)/share/doc/plc
PLC_UNITDIR ?= $(PREFIX)/lib/systemd/system
install: plc-install
.PHONY: plc-install
plc-install: $(PLC_BIN)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(SYSCONFDIR)/plc $(DESTDIR)$(PLC_DOCDIR)/examples \
	    $(DESTDIR)$(PLC_UNITDIR)
	install -m 755 $(PLC_BIN) $(DESTDIR)$(PREFIX)/bin/plc
	@if [ -e $(DESTDIR)$(SYSCONFDIR)/plc/plc.cfg ]; then \
	    echo "keeping existing $(DESTDIR)$(SYSCONFDIR)/plc/plc.cfg"; \
	else \
	    $(PLC_BIN) config > $(DESTDIR)$(SYSCONFDIR)/plc/plc.cfg; \
	    echo "installed default configuration $(DESTDIR)$(SYSCONFDIR)/plc/plc.cfg"; \
	fi
	install -m 644 plc_runtime/examples/load.cfg $(DESTDIR)$(PLC_DOCDIR)/examples/load.cfg
	install -m 644 plc_runtime/README.md $(DESTDIR)$(PLC_DOCDIR)/README.md
	sed -e 's|@BINDIR@|$(PREFIX)/bin|g' -e 's|@SYSCONFDIR@|$(SYSCONFDIR)|g' \
	    -e 's|@DOCDIR@|$(PLC_DOCDIR)|g' plc_runtime/plc.service.in \
	    > $(DESTDIR)$(PLC_UNITDIR)/plc.service
	@echo "installed $(DESTDIR)$(PLC_UNITDIR)/plc.service (systemctl daemon-reload && systemctl enable --now plc)"
