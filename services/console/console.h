/* console.h -- the command console service ([service console]): a line protocol on a local
 * socket (and stdin) through which a person or a script operates a running PLC: each line a
 * command of the command table, each answered with its client, request and "accepted" or the
 * refusal's code and text (services/console/README.md). */
#ifndef CONSOLE_H
#define CONSOLE_H

#define CONSOLE_CONNECTIONS_MAX 8
#define CONSOLE_LINE_MAX 256
#define CONSOLE_IN_MAX 4096      /* lines read but not yet taken (held while a wait runs) */
#define CONSOLE_WAIT_DEFAULT_S 10.0 /* s of runtime time: a wait without its own time-out */
#define CONSOLE_FORCES_LISTED 32   /* `forced` lists at most these (the runtime's limit) */
#define CONSOLE_OUT_MAX 4096     /* answers not yet read by a client: more closes it */
#define CONSOLE_SOCKET_ENV "PLC_CONSOLE_SOCKET"   /* overrides the socket option */
#define CONSOLE_SOCKET_DEFAULT "/tmp/plc-console.sock" /* the shipped table's: plc console */

/* Registers the service "console" (plc_service.h). Options: socket = PATH (a Unix stream
 * socket, made 0660; $PLC_CONSOLE_SOCKET overrides it), stdin = yes|no (default no). */
int console_register(void);
/* `plc console [--socket PATH]`: stdin to a running console, its answers to stdout. */
int console_client_main(int argc, char **argv);

#endif
