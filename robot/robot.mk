# robot.mk -- librobot.a, the robot library the PLC's cyclic programs link: the parameter
# set and its field table, kinematics, path generation, the workspace check of a path, the
# exact dynamics and the dynamic models' driver. No allocation, no I/O, bounded work (the
# boundary check, mk/boundaries.mk, holds it to that with nm). The parameter file and its
# validator are params/, the IDA reference and the reference moves tests/support/.
ROBOT_SRC := $(wildcard robot/*.c)
ROBOT_OBJ := $(ROBOT_SRC:%.c=$(BUILD)/obj/%.o)
ROBOT_LIB := $(BUILD)/lib/librobot.a
# Link needs: librobot.a calls libgenerated.a (link it after this one) and libm.
ROBOT_LDLIBS = -lm
LIBS += $(ROBOT_LIB)

# The folder too: a source removed from it must leave the archive.
$(ROBOT_LIB): $(ROBOT_OBJ) robot
	@mkdir -p $(@D)
	rm -f $@
	$(AR) rcs $@ $(filter %.o,$^)
