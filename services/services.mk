# services.mk -- the runtime services linked into plc (services/README.md): libservices.a
# with the command queue (services/command/), the command console (services/console/) and
# services_app.c, which registers them (plc_service_app_register).
SERVICES_SRC := $(wildcard services/*.c services/*/*.c)
SERVICES_OBJ := $(SERVICES_SRC:%.c=$(BUILD)/obj/%.o)
SERVICES_LIB := $(BUILD)/lib/libservices.a
LIBS += $(SERVICES_LIB)

$(SERVICES_LIB): $(SERVICES_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^

# Before the twin's and the runtime's archives: it calls libplc (plc_client.h).
PLC_APP_LIBS := $(SERVICES_LIB) $(PLC_APP_LIBS)
$(PLC_BIN) $(PLC_INSTALL_DIR)/plc: $(SERVICES_LIB)

# Its tests (tests/services/test_*.c) link it before the common test libraries.
$(BUILD)/tests/services/test_%: tests/services/test_%.c $(SERVICES_LIB) $(TEST_LIBS) | $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(SERVICES_LIB) $(TEST_LIBS) $(TEST_LDLIBS)
