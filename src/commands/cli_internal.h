/*
 * cli_internal.h - what the files of the command line share: main.c (the
 * dispatch, help, exit status, --set) and the commands it calls, cmd_*.c.
 * Private: only src/commands/main.c and cmd_*.c include it.
 */
#ifndef SL_CLI_INTERNAL_H
#define SL_CLI_INTERNAL_H

#include "sl_params.h"

enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2, EXIT_SOLVER = 3, EXIT_INTERRUPTED = 130 };

/* The exit status of rc (0 for SL_OK); an error's message (rc < 0) is
 * printed to stderr first, through sl_text_printable. */
int report(int rc);

/* ---------------------------------------------------------- --set overrides
 * `--set section.key=value` (repeatable) for run, linear and check: the
 * strings go to sl_deck_load_set, which checks them like deck lines. */
#define MAX_SETS 256

typedef struct {
  const char *v[MAX_SETS];
  int n;
} set_list;

/* argv[*i] is "--set": take its argument.  SL_OK or SL_ERR_USAGE. */
int take_set(int argc, char **argv, int *i, set_list *s);

/* Load deck with the overrides; their notes (keys dropped) go to stderr. */
int load_deck(const char *deck, const set_list *s, sl_params *p);

/* The commands: argc, argv after the command's name; the exit status. */
int cmd_solve(int argc, char **argv, int linear); /* run (linear 0), linear */
int cmd_check(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_field(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_collect(int argc, char **argv);
int cmd_sweep(int argc, char **argv);

#endif
