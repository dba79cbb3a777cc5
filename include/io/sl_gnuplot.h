/*
 * sl_gnuplot.h - the one gnuplot driver: a PNG drawn by gnuplot from a script
 * and data files, put into place only when it is a whole PNG.
 *
 * gnuplot never sees a name that came from outside.  Its grammar reads a
 * data file name starting with '<' as a command to run (quoted or not), an
 * output name starting with '|' as a pipe, one starting with '$' as a
 * datablock, and a line break anywhere as the end of the command.  So every
 * file it touches has a fixed name (script.gp, out.png, data1, in1, ...) in
 * a private directory made for the drawing (mkdtemp, mode 0700) next to the
 * PNG, and gnuplot runs with that directory as its working directory; a file
 * the script reads from elsewhere (a result's profiles.csv) is a symbolic
 * link there to its absolute path.  The only text of ours that reaches the
 * script is numbers and titles, which go through sl_gnuplot_quote.
 *
 * Life of a drawing: sl_gnuplot_open; sl_gnuplot_input / sl_gnuplot_data
 * for the files; the commands into sl_gnuplot_script (the terminal and the
 * output are set already); sl_gnuplot_draw runs `gnuplot script.gp`
 * (posix_spawnp, no shell, stdin /dev/null, SIGPIPE and SIGXFSZ at their
 * defaults), checks its exit status and the PNG signature, fsyncs the PNG and
 * renames it into place; sl_gnuplot_destroy removes the private directory
 * on every path.  The messages of each failure are the same for every
 * command that draws.
 */
#ifndef SL_GNUPLOT_H
#define SL_GNUPLOT_H

#include <stdio.h>

typedef struct sl_gnuplot sl_gnuplot;

/* Refuse up front what cannot become the picture png: an empty name, or a
 * name that is an existing directory (or ends in '/').  what names the
 * option for the message (e.g. "-o").  SL_OK or SL_ERR_USAGE. */
int sl_gnuplot_check_target(const char *png, const char *what);

/* Start a drawing of width x height pixels into png (pngcairo when gnuplot
 * has it, else png; font size 11): check the target (as above), create the
 * private directory next to png and the script.  SL_ERR_USAGE (the target),
 * SL_ERR_IO (the directory cannot be made), SL_ERR_NOMEM; *g NULL then. */
int sl_gnuplot_open(sl_gnuplot **g, const char *png, int width, int height);

/* The file at path made readable by the script under a fixed name, written
 * into name (at least 16 bytes): a symbolic link to its absolute path in the
 * private directory.  SL_ERR_IO when path cannot be resolved. */
int sl_gnuplot_input(sl_gnuplot *g, const char *path, char *name);

/* A new data file for the script, open for writing in *f (owned by g: closed
 * and checked by sl_gnuplot_draw), its fixed name into name (16 bytes). */
int sl_gnuplot_data(sl_gnuplot *g, FILE **f, char *name);

/* The script, open for writing (owned by g). */
FILE *sl_gnuplot_script(sl_gnuplot *g);

/* s as a gnuplot single-quoted string (' doubled; gnuplot expands nothing
 * inside single quotes), after sl_text_printable (no line break or other
 * control character can reach the script), cut to 512 bytes of s. */
void sl_gnuplot_quote(FILE *f, const char *s);

/* Close the files and run gnuplot; then the PNG into place.  SL_ERR_IO:
 * "gnuplot is not on PATH: it draws 'PNG' (...)", "gnuplot failed (exit
 * status N) drawing 'PNG'", "gnuplot wrote no PNG drawing 'PNG'", or a file
 * that cannot be written or renamed; png is then as it was. */
int sl_gnuplot_draw(sl_gnuplot *g);

/* Remove the private directory and its files; accepts NULL, sets *g to
 * NULL. */
void sl_gnuplot_destroy(sl_gnuplot **g);

#endif
