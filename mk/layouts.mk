# layouts.mk -- the application's shipped layouts and their measured cost table (issue 9
# item 7): tasks/tasks.cfg (thesis Figure 8.1) and tasks/tasks-class1.cfg (both dynamic
# models in class #1) read tasks/costs.cfg through `cost_table = costs.cfg`.
#  - make bench-costs: re-measures the table under callgrind (tasks/bench/bench_costs.sh,
#    about 15 min: the tests, then `plc demo` in both layouts for the application's class-#1
#    cycle) and rewrites tasks/costs.cfg — commit it with the change that moved it;
#  - make bench-layouts (part of make bench): the table, the class-#1 cycle against the
#    targets, plc check's worst case and the emulated profile of both layouts;
#  - make install / plc-install also installs costs.cfg (always: it belongs to this build)
#    and tasks-class1.cfg as $(SYSCONFDIR)/plc/plc-class1.cfg (an existing one kept) beside
#    plc.cfg, so the relative cost_table resolves there.
LAYOUT_COST_TABLE := tasks/costs.cfg
LAYOUT_CLASS1 := tasks/tasks-class1.cfg
COST_BENCH_TESTS := main1/test_main1_move main1/test_main1_jog main1/test_main1_commands \
    main1/test_error_handling main1/test_app_params main1/test_main1_twin \
    models/test_model_programs models/test_jacobian1

.PHONY: bench-costs bench-layouts plc-install-layouts
bench-costs: $(COST_BENCH_TESTS:%=$(BUILD)/tests/%) $(PLC_BIN)
	./tasks/bench/bench_costs.sh $(BUILD) $(LAYOUT_COST_TABLE)

bench-layouts: $(PLC_BIN)
	./tasks/bench/bench_layouts.sh $(PLC_BIN)
BENCH_TARGETS += bench-layouts

plc-install: plc-install-layouts
plc-install-layouts:
	install -d $(DESTDIR)$(SYSCONFDIR)/plc
	install -m 644 $(LAYOUT_COST_TABLE) $(DESTDIR)$(SYSCONFDIR)/plc/costs.cfg
	@if [ -e $(DESTDIR)$(SYSCONFDIR)/plc/plc-class1.cfg ]; then \
	    echo "keeping existing $(DESTDIR)$(SYSCONFDIR)/plc/plc-class1.cfg"; \
	else \
	    install -m 644 $(LAYOUT_CLASS1) $(DESTDIR)$(SYSCONFDIR)/plc/plc-class1.cfg; \
	    echo "installed the layout $(LAYOUT_CLASS1) as $(DESTDIR)$(SYSCONFDIR)/plc/plc-class1.cfg"; \
	fi
