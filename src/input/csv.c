/*
 * csv.c - the CSV files a user gives softlevel (sl_csv.h): one grammar for
 * the start profile (solve/initial.c) and the fit's scans
 * (analysis/fit_data.c).
 */
#include "sl_csv.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sl_deck.h"
#include "sl_error.h"
#include "sl_text.h"

#define MAX_BYTES (256L << 20) /* of one file: millions of rows */

static char *trim(char *s)
{
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r')) s[--n] = '\0';
  return s;
}

/* Split line at commas in place into at most SL_CSV_MAX_COLS trimmed
 * fields; the count, SL_CSV_MAX_COLS + 1 when there are more. */
static int split(char *line, char **f)
{
  int n = 0;
  for (char *p = line;;) {
    char *c = strchr(p, ',');
    if (c) *c = '\0';
    if (n == SL_CSV_MAX_COLS) return SL_CSV_MAX_COLS + 1;
    f[n++] = trim(p);
    if (!c) return n;
    p = c + 1;
  }
}

/* The next line that is neither blank nor a comment, trimmed, or NULL at
 * the end; c->line is its number. */
static int next_line(sl_csv *c, char **out)
{
  *out = NULL;
  while (c->next) {
    char *l = c->next, *nl = strchr(l, '\n');
    c->next = nl ? nl + 1 : NULL;
    if (nl) *nl = '\0';
    c->line++;
    if (c->line == 1 && !strncmp(l, "\xEF\xBB\xBF", 3)) l += 3; /* a byte order mark */
    l = trim(l);                                                /* also the CR of a CR LF ending */
    if (strchr(l, '\r'))
      SL_ERROR(SL_ERR_DECK,
               "%s:%ld: expected lines that end in LF or CR LF, got a carriage "
               "return (CR) inside the line: a file with CR-only line endings? (convert it, "
               "e.g. tr '\\r' '\\n')",
               c->path, c->line);
    if (!l[0] || l[0] == '#') continue;
    *out = l;
    return SL_OK;
  }
  return SL_OK;
}

static int header(sl_csv *c, char *l)
{
  c->header_line = c->line;
  c->ncol = split(l, c->field);
  if (c->ncol > SL_CSV_MAX_COLS)
    SL_ERROR(SL_ERR_DECK, "%s:%ld: expected a header of at most %d columns, got more", c->path,
             c->line, SL_CSV_MAX_COLS);
  for (int k = 0; k < c->ncol; k++) {
    char *f = c->field[k], *open = strchr(f, '[');
    if (strchr(f, '\t'))
      SL_ERROR(SL_ERR_DECK,
               "%s:%ld: expected comma-separated columns, got a tab inside "
               "column %d of the header: a tab-separated file? (the columns are separated "
               "by commas)",
               c->path, c->line, k + 1);
    c->unit[k] = NULL;
    if (open) {
      char *close = strrchr(open, ']');
      *open = '\0';
      if (close) {
        *close = '\0';
        c->unit[k] = trim(open + 1);
      }
    }
    c->name[k] = trim(f);
    for (int j = 0; j < k; j++)
      if (c->name[j][0] && !strcmp(c->name[j], c->name[k]))
        SL_ERROR(SL_ERR_DECK, "%s:%ld: expected one column '%s', got two (columns %d and %d)",
                 c->path, c->line, c->name[k], j + 1, k + 1);
  }
  return SL_OK;
}

int sl_csv_open(sl_csv *c, const char *path, const char *what, const char *example)
{
  memset(c, 0, sizeof *c);
  c->path = path;
  size_t n = 0;
  char *text = sl_text_read_file(path, (size_t)MAX_BYTES - 1, &n);
  if (!text) {
    if (errno == ENOMEM) SL_ERROR(SL_ERR_NOMEM, "%s: out of memory reading the %s", path, what);
    if (errno == EFBIG)
      SL_ERROR(SL_ERR_DECK, "%s: expected a %s of less than %ld bytes, got a larger file", path,
               what, MAX_BYTES);
    if (errno == EIO) SL_ERROR(SL_ERR_DECK, "%s: cannot read the %s", path, what);
    SL_ERROR(SL_ERR_DECK, "%s: cannot open the %s: %s", path, what, strerror(errno));
  }
  c->text = c->next = text;
  int rc = SL_OK;
  char *l = NULL;
  if (memchr(text, '\0', n))
    rc = SL_SET(SL_ERR_DECK, "%s: expected a CSV text file, got a binary file (NUL byte)", path);
  else if ((rc = next_line(c, &l)) == SL_OK && !l)
    rc = SL_SET(SL_ERR_DECK, "%s: expected a CSV %s with a header such as '%s', got an empty file",
                path, what, example);
  else if (rc == SL_OK)
    rc = header(c, l);
  if (rc < 0) sl_csv_close(c);
  return rc;
}

int sl_csv_column(const sl_csv *c, const char *name)
{
  for (int k = 0; k < c->ncol; k++)
    if (!strcmp(c->name[k], name)) return k;
  return -1;
}

int sl_csv_unit(const sl_csv *c, int col, const char *si, const char *example_unit, double *mul,
                double *div)
{
  const char *name = c->name[col], *unit = c->unit[col];
  if (!unit || !unit[0])
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: column '%s': expected its unit in brackets, e.g. '%s [%s]', "
             "got none",
             c->path, c->header_line, name, name, example_unit);
  char why[300];
  int rc = sl_deck_unit_factor(unit, si, mul, div, why, sizeof why);
  if (rc == SL_ERR_INVALID) {
    int len = !strcmp(si, "m");
    SL_ERROR(SL_ERR_DECK, "%s:%ld: column '%s [%s]': expected a %s unit (e.g. %s), got %s", c->path,
             c->header_line, name, unit, len ? "length" : "time", len ? "nm, um" : "s, min, h",
             why);
  }
  return rc;
}

int sl_csv_row(sl_csv *c)
{
  char *l;
  SL_TRY(next_line(c, &l));
  if (!l) return 0;
  int nf = split(l, c->field);
  if (nf > SL_CSV_MAX_COLS)
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: expected %d comma-separated fields as in the header "
             "(line %ld), got more than %d",
             c->path, c->line, c->ncol, c->header_line, SL_CSV_MAX_COLS);
  if (nf != c->ncol)
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: expected %d comma-separated fields as in the header "
             "(line %ld), got %d%s",
             c->path, c->line, c->ncol, c->header_line, nf,
             nf == 1 && strchr(c->field[0], '\t') ? " (tabs: the columns are separated by commas)"
                                                  : "");
  return 1;
}

int sl_csv_number(const sl_csv *c, int col, double mul, double div, double *out)
{
  const char *field = c->field[col], *name = c->name[col], *end, *why;
  double v = 0.0;
  char shown[160];
  sl_text_shortened(shown, sizeof shown, field, 80);
  const char *tab = strchr(field, '\t') ? " (a tab: the columns are separated by commas)" : "";
  int bad = sl_deck_number(field, &v, &end, &why);
  if (end == field || (!bad && *end))
    SL_ERROR(SL_ERR_DECK, "%s:%ld: column '%s': expected a number, got '%s'%s", c->path, c->line,
             name, shown, tab);
  if (bad && !strcmp(why, "hexadecimal"))
    SL_ERROR(SL_ERR_DECK, "%s:%ld: column '%s': expected a decimal number, got '%s' (hexadecimal)",
             c->path, c->line, name, shown);
  if (bad && !strcmp(why, "it underflows double precision"))
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: column '%s': expected a number of at least %.3g in "
             "magnitude, got '%s' (it underflows double precision)",
             c->path, c->line, name, DBL_MIN, shown);
  double si = v * mul / div;
  if (bad || !isfinite(si))
    SL_ERROR(SL_ERR_DECK, "%s:%ld: column '%s': expected a finite number, got '%s'", c->path,
             c->line, name, shown);
  if (si != 0.0 && fabs(si) < DBL_MIN)
    SL_ERROR(SL_ERR_DECK,
             "%s:%ld: column '%s': expected a value of at least %.3g (SI units) in "
             "magnitude, got '%s' (%.3g, below double precision's normal range)",
             c->path, c->line, name, DBL_MIN, shown, si);
  *out = si;
  return SL_OK;
}

void sl_csv_close(sl_csv *c)
{
  free(c->text);
  c->text = c->next = NULL;
}
