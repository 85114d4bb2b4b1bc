# drive.mk -- libdrive.a, the drive frame between the PLC and its servo drives (drive/): the
# frame (drive_frame.h), its STRUCT descriptors and the bus variable names of the axes
# (drive_frame_types.c). The axis layer (tasks/) and the I/O driver (twin/) both link it.
DRIVE_SRC := $(wildcard drive/*.c)
DRIVE_OBJ := $(DRIVE_SRC:%.c=$(BUILD)/obj/%.o)
DRIVE_LIB := $(BUILD)/lib/libdrive.a
# Link needs: the descriptors name the elementary types of libplc.a (plc_types.c), linked
# after it; no other library.
DRIVE_LDLIBS =
LIBS += $(DRIVE_LIB)

$(DRIVE_LIB): $(DRIVE_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $^
