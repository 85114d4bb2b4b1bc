/* plc_command.h -- subcommands of `plc` that a binary's parts add (`plc demo`, `plc
 * experiment` from the twin): registered by name at start-up, so the runtime core names none
 * of them. */
#ifndef PLC_COMMAND_H
#define PLC_COMMAND_H

#define PLC_COMMANDS_MAX 8

/* main(argc, argv) of the subcommand: argv[0] is its name. Returns the exit status. */
typedef int (*PlcCommandFn)(int argc, char **argv);

/* name: [a-z]+, not one of the runtime's own (run, check, vars, config, programs, doctor,
 * drivers, services, help); usage: its line(s) for `plc help`, kept as a pointer.
 * PLC_OK, PLC_ERR_ARG, PLC_ERR_DUPLICATE, PLC_ERR_FULL. */
int plc_command_register(const char *name, PlcCommandFn fn, const char *usage);
PlcCommandFn plc_command_find(const char *name);
int plc_command_count(void);
const char *plc_command_usage(int i);
/* Defined by the binary (like plc_app_register): registers its subcommands. 0, or non-zero
 * on a failed registration. */
int plc_command_app_register(void);
/* 1 once SIGINT, SIGTERM or SIGHUP came (plc installs the handlers before it calls a
 * subcommand): a long subcommand polls it and ends at its next step, said. */
int plc_command_stopping(void);

#endif
