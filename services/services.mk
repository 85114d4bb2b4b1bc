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

# After the demo's archive (plc demo's operator is a client of main1_client.c), before the
# runtime's: it calls libplc (plc_client.h) and the tasks' descriptors (objects of plc).
PLC_APP_LIBS += $(SERVICES_LIB)
$(PLC_BIN) $(PLC_INSTALL_DIR)/plc: $(SERVICES_LIB)
