/*
 * sweep_collect.c - `softlevel collect DIR`: manifest.csv, each run's
 * summary.json (status, wall time) and series.csv joined into DIR/sweep.csv,
 * a row per run and output time; a run that is not ok is listed (without
 * series rows when it is missing or still running), never dropped, and a
 * result that is not whole (sl_result_check) is refused.
 */
#define _GNU_SOURCE /* open_memstream is POSIX 2008; getline */
#include "sl_sweep.h"
#include "sweep_internal.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sl_error.h"
#include "sl_format.h"
#include "sl_output.h"
#include "sl_result.h"
#include "sl_text.h"
#include "sl_mem.h"

/* The first line of path without its newline, malloc'd; NULL if none. */
static char *first_line(const char *path)
{
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  char *line = NULL;
  size_t cap = 0;
  ssize_t n = getline(&line, &cap, f);
  fclose(f);
  if (n <= 0) {
    free(line);
    return NULL;
  }
  line[strcspn(line, "\r\n")] = '\0';
  return line;
}

typedef struct {
  char *params; /* "run,<values>" */
  char *out;    /* the run's output directory, relative to the sweep directory */
} manifest_row;

int sl_sweep_collect(const char *dir, FILE *out)
{
  char path[PATH_CAP + 128];
  snprintf(path, sizeof path, "%s/manifest.csv", dir);
  char *man = sl_text_read_file(path, SIZE_MAX, NULL);
  if (!man) /* exit 2, as collect --help says */
    SL_ERROR(SL_ERR_USAGE, "%s: not a sweep directory (cannot read %s: %s)", dir, path,
             strerror(errno));
  char *text = NULL, *series_header = NULL;
  size_t len = 0;
  manifest_row *rows = NULL;
  long nrun = 0, nbad = 0;
  int rc = SL_OK;
  FILE *f = open_memstream(&text, &len);
  if (!f) {
    free(man);
    SL_ERROR(SL_ERR_NOMEM, "out of memory");
  }

  /* the manifest: run,<swept columns>,deck,output */
  char *save = NULL, *line = strtok_r(man, "\n", &save);
  char *hdr_end = line ? strstr(line, ",deck,output") : NULL;
  if (!line || strncmp(line, "run,", 4) || !hdr_end || hdr_end[12]) {
    SL_FAIL(rc, done, SL_ERR_DECK, "%s: expected a header 'run,...,deck,output', got '%.80s'", path,
            line ? line : "");
  }
  *hdr_end = '\0';
  const char *params_header = line;
  while ((line = strtok_r(NULL, "\n", &save))) {
    char *o = strrchr(line, ','), *d = o ? (*o = '\0', strrchr(line, ',')) : NULL;
    if (!d) {
      SL_FAIL(rc, done, SL_ERR_DECK, "%s: expected rows 'run,...,deck,output', got '%.80s'", path,
              line);
    }
    *d = '\0';
    manifest_row *r2 = realloc(rows, (size_t)(nrun + 1) * sizeof *r2);
    if (!r2) {
      SL_FAIL(rc, done, SL_ERR_NOMEM, "out of memory");
    }
    rows = r2;
    rows[nrun].params = line;
    rows[nrun].out = o + 1;
    nrun++;
  }

  /* the series columns: the runs' series.csv header, which must be one */
  for (long r = 0; r < nrun; r++) {
    snprintf(path, sizeof path, "%s/%s/series.csv", dir, rows[r].out);
    char *h = first_line(path);
    if (!h) continue;
    if (!series_header) {
      series_header = h;
    } else {
      int same = !strcmp(h, series_header);
      if (!same)
        rc = SL_SET(SL_ERR_DECK, "%s: expected the columns '%s' of the other runs, got '%s'", path,
                    series_header, h);
      free(h);
      if (!same) goto done;
    }
  }
  int ncol = 0;
  if (series_header) {
    ncol = 1;
    for (const char *c = series_header; *c; c++) ncol += *c == ',';
  }
  fprintf(f, "%s,status,wall_s%s%s\n", params_header, ncol ? "," : "", ncol ? series_header : "");

  for (long r = 0; r < nrun; r++) {
    const char *params = rows[r].params;
    char id[64];
    snprintf(id, sizeof id, "%.*s", (int)strcspn(params, ","), params);
    /* status and wall time from summary.json (sl_result, its one reader) */
    char status[32] = "missing", wall[64] = "";
    char rundir[PATH_CAP + 64];
    snprintf(rundir, sizeof rundir, "%s/%s", dir, rows[r].out);
    snprintf(path, sizeof path, "%s/summary.json", rundir);
    int no_summary = access(path, F_OK) != 0;
    if (!no_summary) {
      sl_result *s = NULL;
      if ((rc = sl_result_open(&s, rundir, SL_RESULT_SUMMARY)) < 0) goto done;
      snprintf(status, sizeof status, "%s", s->status);
      double w = sl_result_number(s, "wall_s");
      if (!isnan(w)) sl_format_shortest(wall, w);
      sl_result_close(&s);
    }
    /* a result is whole by the rules compare applies (sl_result: a cut
     * series.csv row is refused, not collected); "running" (still going,
     * or killed) is listed without rows: its files are incomplete; no
     * summary.json at all is "missing" */
    int listed_only = no_summary || !strcmp(status, "running");
    if (!listed_only && (rc = sl_result_check(rundir, SL_RESULT_ALLOW_INCOMPLETE)) < 0) goto done;
    /* a row per output time of series.csv (after its header) */
    snprintf(path, sizeof path, "%s/%s/series.csv", dir, rows[r].out);
    char *series = listed_only ? NULL : sl_text_read_file(path, SIZE_MAX, NULL);
    char *ssave = NULL, *sl = series ? strtok_r(series, "\n", &ssave) : NULL;
    long nrows = 0;
    while (sl && (sl = strtok_r(NULL, "\n", &ssave))) {
      fprintf(f, "%s,%s,%s,%s\n", params, status, wall, sl);
      nrows++;
    }
    free(series);
    if (!nrows) { /* no output time: listed all the same, series columns empty */
      fprintf(f, "%s,%s,%s", params, status, wall);
      for (int i = 0; i < ncol; i++) fputc(',', f);
      fputc('\n', f);
    }
    if (strcmp(status, "ok")) {
      nbad++;
      char si[SL_TEXT_CAP(64)], ss[SL_TEXT_CAP(32)], sd[SL_TEXT_CAP(PATH_CAP)];
      fprintf(out, "run %s: %s (%ld output times; log %s/logs/%s.log)\n",
              sl_text_printable(si, sizeof si, id), sl_text_printable(ss, sizeof ss, status), nrows,
              sl_text_printable(sd, sizeof sd, dir), si);
    }
  }
done:;
  int bad = ferror(f);
  if ((fclose(f) || bad) && rc == SL_OK) rc = SL_SET(SL_ERR_NOMEM, "out of memory");
  if (rc == SL_OK) {
    snprintf(path, sizeof path, "%s/sweep.csv", dir);
    rc = sl_output_put_file(path, text, len);
  }
  if (rc == SL_OK) {
    char sd[SL_TEXT_CAP(PATH_CAP)];
    fprintf(out, "wrote %s/sweep.csv: %ld runs, %ld ok, %ld not ok\n",
            sl_text_printable(sd, sizeof sd, dir), nrun, nrun - nbad, nbad);
    if (nbad)
      rc = SL_SET(SL_ERR_SOLVER, "%s: %ld of %ld runs are not ok (listed above)", dir, nbad, nrun);
  }
  SL_FREE_ALL(rows, text, series_header, man);
  return rc;
}
