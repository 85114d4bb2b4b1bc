# portable.mk -- `make check-portable` (a prerequisite of `make test`): every C file of the
# PLC application (tasks/, with the drive frame's descriptors of drive/) and of the generated
# model code (generated/) compiles as strict
# ISO C99 with the host compiler (-std=c99 -pedantic -Werror) and with Debian's ARM
# cross-compiler (arm-linux-gnueabihf-gcc, installed by mk/setup.sh from
# mk/debian-packages.txt): a soft-PLC port to a 32-bit ARM target needs no change. Both
# against the tasks' staged include root (mk/boundaries.mk). Objects (and their .d files,
# so a changed header recompiles) under $(BUILD)/portable/; nothing links them.
PORTABLE_CC_ARM ?= arm-linux-gnueabihf-gcc
PORTABLE_FLAGS = -std=c99 -pedantic -Wall -Wextra -Werror -O2 -MMD -MP
PORTABLE_SRC := $(wildcard tasks/*.c tasks/motion/*.c tasks/main/*.c drive/*.c generated/*.c)
PORTABLE_HOST_OBJ := $(PORTABLE_SRC:%.c=$(BUILD)/portable/host/%.o)
PORTABLE_ARM_OBJ := $(PORTABLE_SRC:%.c=$(BUILD)/portable/arm/%.o)

$(BUILD)/portable/host/%.o: %.c | $(TASKS_INCLUDE_STAMP) $(SETUP_DEB)
	@mkdir -p $(@D)
	$(CC) $(TASKS_CPPFLAGS) $(PORTABLE_FLAGS) -c $< -o $@

$(BUILD)/portable/arm/%.o: %.c | $(TASKS_INCLUDE_STAMP) $(SETUP_DEB)
	@mkdir -p $(@D)
	@command -v $(PORTABLE_CC_ARM) >/dev/null || { echo "check-portable: $(PORTABLE_CC_ARM) not" \
	    "found: run make setup (mk/debian-packages.txt: gcc-arm-linux-gnueabihf)" >&2; exit 1; }
	$(PORTABLE_CC_ARM) $(TASKS_CPPFLAGS) $(PORTABLE_FLAGS) -c $< -o $@

.PHONY: check-portable
check-portable: $(PORTABLE_HOST_OBJ) $(PORTABLE_ARM_OBJ)
	@echo "check-portable: $(words $(PORTABLE_SRC)) files of tasks/, drive/ and generated/ compile with" \
	    "$(CC) and $(PORTABLE_CC_ARM), -std=c99 -pedantic -Werror"
