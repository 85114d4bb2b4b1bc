# tasks.mk -- the robot application (tasks/): its programs, linked into $(BUILD)/bin/plc
# through PLC_APP_OBJS (plc_app.c defines plc_app_register), and its task table
# tasks/tasks.cfg (thesis Figure 8.1), the table `plc` reads without --config.
# Included before plc_runtime/plc_runtime.mk, which uses the variables set here.
TASKS_SRC := $(wildcard tasks/*.c)
TASKS_OBJ := $(TASKS_SRC:%.c=$(BUILD)/obj/%.o)
PLC_APP_OBJS += $(TASKS_OBJ)

# The task table: the source-tree file for the build tree's plc, the installed copy
# ($(SYSCONFDIR)/plc/plc.cfg, written by `make install`) for the installed plc.
PLC_APP_CONFIG := tasks/tasks.cfg
PLC_DEFAULT_CONFIG := $(CURDIR)/$(PLC_APP_CONFIG)
