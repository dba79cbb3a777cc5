/*
 * restart.c - the state of a result directory at one of its output times,
 * for the `restart` initial shape and `run --resume` (see sl_restart.h).
 *
 * The liquid thickness is reconstructed from the two surfaces written for
 * every cell, H = h_m - delta_m, and Delta = H - h0, turned from values at
 * the centres into cell averages for [grid] order = 4 (docs/model.md §1: h is
 * the liquid-air interface and delta the solid-liquid one, both above the
 * undeformed solid).  Every number in profiles.csv is %.17g, which strtod
 * reads back to the double that was printed, so the only error is the
 * rounding of the two subtractions (sl_restart.h).
 *
 * profiles.csv is read through sl_result's stream (SL_RESULT_STREAM), one
 * block at a time: only the block being read and the best one so far are
 * held, so a long run's file of gigabytes costs its reading time, not its
 * size in memory.  It is read to its end whatever time is asked for, and it
 * and series.csv must be the whole of what summary.json says was written:
 * sl_result's rules, with its messages and status (SL_ERR_USAGE, the same
 * as compare, field and plot give).  What is restart's own (SL_ERR_DECK): the
 * deck against the result: the grid and physics of summary.json (%.17g
 * numbers and the choice names output.c writes), every block on the deck's
 * cell centres with a positive liquid thickness, the time asked for; the
 * deck of a resumed run from deck.ini, through the deck module itself,
 * compared with its comments aside and the SL_RESUME_MAY_CHANGE keys
 * allowed to differ.
 */
#include "sl_restart.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cJSON.h>

#include "sl_deck.h"
#include "sl_stencil.h"
#include "sl_error.h"
#include "sl_output.h"
#include "sl_result.h"
#include "sl_text.h"

#define PATH_CAP 4200
#define REL_TOL 1e-12

/* dir/name into buf. */
static int join(char *buf, size_t cap, const char *dir, const char *name)
{
  int k = snprintf(buf, cap, "%s/%s", dir, name);
  if (k < 0 || (size_t)k >= cap)
    SL_ERROR(SL_ERR_DECK, "result directory name too long (%zu bytes)", strlen(dir));
  return SL_OK;
}

static int status_complete(const char *s)
{
  return !strcmp(s, "ok") || !strcmp(s, "failed") || !strcmp(s, "interrupted");
}

/* v as the shortest %.Ng text that reads back to it (for messages: -2e-05,
 * not -2.0000000000000002e-05).  buf holds at least 32 bytes. */
static const char *num(char *buf, double v)
{
  for (int prec = 1; prec <= 17; prec++) {
    snprintf(buf, 32, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) {
      /* 50, not 5e+01 */
      double a = fabs(v);
      int d = a >= 1.0 && a < 1e16 ? (int)floor(log10(a)) + 1 : 0;
      if (d > prec) snprintf(buf, 32, "%.*g", d, v);
      break;
    }
  }
  return buf;
}

static int same(double a, double b)
{
  return a == b || fabs(a - b) <= REL_TOL * fmax(fabs(a), fabs(b));
}

/* One number of summary.json (object obj, field name) against the deck's
 * value v of [section] key. */
static int check_num(const cJSON *obj, const char *name, const char *key, double v,
                     const char *unit, const char *where)
{
  const cJSON *it = obj ? cJSON_GetObjectItemCaseSensitive(obj, name) : NULL;
  if (!cJSON_IsNumber(it)) SL_ERROR(SL_ERR_DECK, "%s: no number %s in summary.json", where, name);
  char na[32], nb[32];
  if (!same(it->valuedouble, v))
    SL_ERROR(SL_ERR_DECK,
             "%s: %s differs: the result has %s %s, the deck has %s %s (a restart needs "
             "the same grid and physics)",
             where, key, num(na, it->valuedouble), unit, num(nb, v), unit);
  return SL_OK;
}

static int check_str(const cJSON *obj, const char *name, const char *key, const char *v,
                     const char *where)
{
  const cJSON *it = obj ? cJSON_GetObjectItemCaseSensitive(obj, name) : NULL;
  if (!cJSON_IsString(it)) SL_ERROR(SL_ERR_DECK, "%s: no string %s in summary.json", where, name);
  if (strcmp(it->valuestring, v))
    SL_ERROR(SL_ERR_DECK,
             "%s: %s differs: the result has %s, the deck has %s (a restart needs the same "
             "grid and physics)",
             where, key, it->valuestring, v);
  return SL_OK;
}

/* check_str for the choice key [section] key, named as the deck names it. */
static int check_choice(const cJSON *obj, const char *name, const char *section, const char *key,
                        int choice, const char *where)
{
  char label[64];
  snprintf(label, sizeof label, "[%s] %s", section, key);
  return check_str(obj, name, label, sl_deck_choice_name(section, key, choice), where);
}

/* The grid and the physics of summary.json against p. */
static int check_summary(const cJSON *root, const sl_params *p, const char *where)
{
  const cJSON *g = cJSON_GetObjectItemCaseSensitive(root, "grid");
  const cJSON *c = g ? cJSON_GetObjectItemCaseSensitive(g, "cells") : NULL;
  if (!cJSON_IsNumber(c)) SL_ERROR(SL_ERR_DECK, "%s: no grid.cells in summary.json", where);
  if (c->valuedouble != (double)p->cells)
    SL_ERROR(SL_ERR_DECK,
             "%s: [grid] cells differs: the result has %.17g, the deck has %ld (a restart "
             "needs the same grid and physics)",
             where, c->valuedouble, p->cells);
  SL_TRY(check_num(g, "xmin_m", "[grid] xmin", p->xmin, "m", where));
  SL_TRY(check_num(g, "xmax_m", "[grid] xmax", p->xmax, "m", where));
  const cJSON *par = cJSON_GetObjectItemCaseSensitive(root, "parameters");
  SL_TRY(check_num(par, "h1_m", "[film] h1", p->h1, "m", where));
  SL_TRY(check_num(par, "h2_m", "[film] h2", p->h2, "m", where));
  SL_TRY(check_num(par, "gamma_N_per_m", "[film] gamma", p->gamma, "N/m", where));
  SL_TRY(check_num(par, "eta_Pa_s", "[film] eta", p->eta, "Pa s", where));
  SL_TRY(check_choice(par, "substrate", "substrate", "type", (int)p->substrate, where));
  SL_TRY(check_num(par, "mu_Pa", "[substrate] mu", p->mu, "Pa", where));
  SL_TRY(check_num(par, "s0_m", "[substrate] s0", p->s0, "m", where));
  /* poisson: results older than the key have none, and were incompressible */
  if (par && cJSON_GetObjectItemCaseSensitive(par, "poisson"))
    SL_TRY(check_num(par, "poisson", "[substrate] poisson", p->poisson, "", where));
  else if (p->poisson != 0.5)
    SL_ERROR(SL_ERR_DECK,
             "%s: [substrate] poisson differs: the result has none (an incompressible layer, "
             "0.5), the deck has %g (a restart needs the same grid and physics)",
             where, p->poisson);
  SL_TRY(check_choice(par, "mobility", "model", "mobility", (int)p->mobility, where));
  SL_TRY(check_choice(par, "drag", "model", "drag", (int)p->drag, where));
  SL_TRY(check_choice(par, "liquid", "model", "liquid", (int)p->liquid, where));
  SL_TRY(check_choice(par, "wall_shear", "model", "wall_shear", (int)p->wall_shear, where));
  /* the shear's screening form: only with the wall shear; results older than
   * the key have none, and were screened by the default (quartic) form */
  if (p->wall_shear != SL_WALL_SHEAR_OFF) {
    if (par && cJSON_GetObjectItemCaseSensitive(par, "shear_screening"))
      SL_TRY(check_choice(par, "shear_screening", "model", "shear_screening",
                          (int)p->shear_screening, where));
    else if (p->shear_screening != SL_SHEAR_SCREEN_QUARTIC)
      SL_ERROR(SL_ERR_DECK,
               "%s: [model] shear_screening differs: the result has none (quartic), the deck "
               "has %s (a restart needs the same grid and physics)",
               where, sl_deck_choice_name("model", "shear_screening", (int)p->shear_screening));
  }
  { /* [model] curvature: a result from before the key is small_slope's */
    const cJSON *cv = par ? cJSON_GetObjectItemCaseSensitive(par, "curvature") : NULL;
    if (cv || p->curvature != SL_CURVATURE_SMALL_SLOPE)
      SL_TRY(check_choice(par, "curvature", "model", "curvature", (int)p->curvature, where));
  }
  return SL_OK;
}

/* The block of dir's profiles.csv at from (NaN: the last one), read as a
 * stream through sl_result (r opened with SL_RESULT_STREAM): every block on
 * the deck's grid with a positive liquid thickness, the file and series.csv
 * the whole of what summary.json says was written (sl_result's rules and
 * messages), then the state of the block asked for. */
static int read_block(sl_result *r, double from, const sl_params *p, double *Delta, double *t0)
{
  char sp[SL_TEXT_CAP(PATH_CAP)], path[PATH_CAP];
  SL_TRY(join(path, sizeof path, r->dir, "profiles.csv"));
  sl_text_printable(sp, sizeof sp, path);
  long n = p->cells;
  double h0 = sl_params_h0(p), dx = (p->xmax - p->xmin) / (double)n;
  double *best = malloc((size_t)n * sizeof *best);
  if (!best) SL_ERROR(SL_ERR_NOMEM, "out of memory for a %ld-cell state", n);
  double tfirst = NAN, tlast = NAN, tbest = NAN;
  long blocks = 0;
  int found = 0, rc;
  sl_result_block b;
  while ((rc = sl_result_next(r, &b)) == 1) {
    /* a block of other cells than the deck's (and so than summary.json's,
     * check_summary): sl_result refuses it at the end */
    if (b.n != n) continue;
    for (long i = 0; i < n; i++) {
      double xc = p->xmin + ((double)i + 0.5) * dx;
      if (!(fabs(b.x[i] - xc) <= 1e-9 * dx)) {
        char na[32], nb[32];
        free(best);
        SL_ERROR(SL_ERR_DECK, "%s:%ld: x = %s m is not the deck's cell centre %s m", sp, b.line + i,
                 num(na, b.x[i]), num(nb, xc));
      }
      if (!(b.h[i] - b.d[i] > 0.0)) {
        free(best);
        SL_ERROR(SL_ERR_DECK,
                 "%s:%ld: the liquid thickness h_m - delta_m = %.17g m is not positive", sp,
                 b.line + i, b.h[i] - b.d[i]);
      }
    }
    if (blocks++ == 0) tfirst = b.t;
    tlast = b.t;
    int match = !found && (isnan(from) || (from == 0.0 ? fabs(b.t) <= 1e-300 : same(b.t, from)));
    if (match) {
      for (long i = 0; i < n; i++) best[i] = (b.h[i] - b.d[i]) - h0;
      tbest = b.t;
      found = !isnan(from);
    }
  }
  if (rc == SL_OK && isnan(tbest)) {
    char a[32], c1[32], c2[32];
    rc = SL_SET(SL_ERR_DECK, "%s has no output time %s s (it has %ld, from %s s to %s s)", sp,
                num(a, from), blocks, num(c1, tfirst), num(c2, tlast));
  }
  /* profiles.csv holds values at the centres; the state is cell averages
   * (sl_stencil.h: at order 4 they differ by O(dx^2 h''), at order 2 they
   * are the same numbers).  The conversion keeps the sum: the mass. */
  if (rc == SL_OK && sl_stencil_to_averages(p->order, best, Delta, n) < 0)
    rc = SL_SET(SL_ERR_NOMEM, "out of memory for the %ld-cell restart state", n);
  if (rc == SL_OK) *t0 = tbest;
  free(best);
  return rc;
}

int sl_restart_state(const char *dir, double from_time_s, const sl_params *p, double *Delta,
                     double *t0_s)
{
  if (!dir || !p || !Delta || !t0_s) SL_ERROR(SL_ERR_INVALID, "sl_restart_state: NULL argument");
  if (!isnan(from_time_s) && !(from_time_s >= 0.0 && isfinite(from_time_s)))
    SL_ERROR(SL_ERR_DECK, "restart: from_time = %g s is not an output time (t >= 0)", from_time_s);
  char sp[SL_TEXT_CAP(PATH_CAP)];
  sl_text_printable(sp, sizeof sp, dir);
  char where[sizeof sp + 64];
  snprintf(where, sizeof where, "restart from %s", sp);
  sl_result *r = NULL;
  SL_TRY(sl_result_open(&r, dir, SL_RESULT_STREAM | SL_RESULT_ALLOW_INCOMPLETE));
  int rc = check_summary(r->summary, p, where);
  if (rc == SL_OK) rc = read_block(r, from_time_s, p, Delta, t0_s);
  sl_result_close(&r);
  return rc;
}

int sl_restart_start(const sl_params *p, const char *outdir, double *Delta, double *t0_s)
{
  if (!p || !outdir || !Delta || !t0_s) SL_ERROR(SL_ERR_INVALID, "sl_restart_start: NULL argument");
  if (p->initial != SL_INITIAL_RESTART)
    SL_ERROR(SL_ERR_INVALID, "sl_restart_start: the deck's shape is not restart");
  char fsp[SL_TEXT_CAP(SL_PATH_CAP)], osp[SL_TEXT_CAP(PATH_CAP)], dsp[SL_TEXT_CAP(SL_PATH_CAP)];
  sl_text_printable(fsp, sizeof fsp, p->from_dir);
  sl_text_printable(osp, sizeof osp, outdir);
  sl_text_printable(dsp, sizeof dsp, p->deck_path);
  /* the same directory however it is spelled or linked: its device and inode */
  struct stat a, b;
  if (stat(p->from_dir, &a) == 0 && stat(outdir, &b) == 0 && a.st_dev == b.st_dev &&
      a.st_ino == b.st_ino)
    SL_ERROR(SL_ERR_DECK,
             "%s: [initial] from = %s is the output directory %s itself: a run there replaces "
             "the result it would start from; write the restart into another -o DIR",
             dsp, fsp, osp);
  double t0;
  SL_TRY(sl_restart_state(p->from_dir, p->from_time, p, Delta, &t0));
  double last = p->n_outputs ? p->t_out[p->n_outputs - 1] : -INFINITY;
  if (!(last > t0)) {
    char na[32], nb[32];
    SL_ERROR(SL_ERR_DECK,
             "%s: the restart from %s starts at t = %s s, and the deck's last output time is "
             "%s s: nothing to compute (give [time] outputs after %s s, or an earlier "
             "[initial] from_time)",
             dsp, fsp, num(na, t0), num(nb, last), na);
  }
  *t0_s = t0;
  return SL_OK;
}

/* ---------------------------------------------------------------- resume */

/* The effective deck p as sl_deck_write text (malloc'ed). */
static char *deck_text(const sl_params *p)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) return NULL;
  int rc = sl_deck_write(f, p);
  if (fclose(f) != 0 || rc < 0) {
    free(buf);
    return NULL;
  }
  return buf;
}

/* The next line of *s that is not a comment, as [b, e) without '\n'; 0 at
 * the end. */
static int next_line(const char **s, const char **b, const char **e)
{
  while (**s) {
    const char *l = *s, *nl = strchr(l, '\n');
    const char *end = nl ? nl : l + strlen(l);
    *s = nl ? nl + 1 : end;
    if (*l == '#') continue;
    *b = l;
    *e = end;
    return 1;
  }
  return 0;
}

/* The value of a "key = value" line (or the whole continuation line),
 * without the blanks around it and a trailing '#' comment, into out. */
static void value_of(const char *b, const char *e, char *out, size_t cap)
{
  const char *eq = memchr(b, '=', (size_t)(e - b));
  const char *v = eq ? eq + 1 : b;
  const char *hash = memchr(v, '#', (size_t)(e - v)); /* rtol = auto's comment */
  if (hash) e = hash;
  while (v < e && (*v == ' ' || *v == '\t')) v++;
  while (e > v && (e[-1] == ' ' || e[-1] == '\t')) e--;
  snprintf(out, cap, "%.*s", (int)(e - v), v);
}

/* [b, e) without its comment ('#' starts one anywhere on a deck line, so no
 * value holds it: deck.c) and the blanks before it. */
static void strip_comment(const char *b, const char **e)
{
  const char *hash = memchr(b, '#', (size_t)(*e - b));
  if (hash) *e = hash;
  while (*e > b && ((*e)[-1] == ' ' || (*e)[-1] == '\t')) (*e)--;
}

/* The key of a "key = value" line [b, e) into key; 0 for any other line. */
static int key_of(const char *b, const char *e, char *key, size_t cap)
{
  const char *eq = memchr(b, '=', (size_t)(e - b));
  if (!eq || *b == ' ' || *b == '[') return 0;
  while (eq > b && eq[-1] == ' ') eq--;
  snprintf(key, cap, "%.*s", (int)(eq - b), b);
  return 1;
}

#define RESUME_KEY_NAME_(k) #k,
static const char *const resume_may_change[] = {SL_RESUME_MAY_CHANGE(RESUME_KEY_NAME_)};

static int may_change(const char *section, const char *key)
{
  if (strcmp(section, "[solver]")) return 0;
  for (size_t i = 0; i < sizeof resume_may_change / sizeof *resume_may_change; i++)
    if (!strcmp(key, resume_may_change[i])) return 1;
  return 0;
}

/* The two deck texts line by line, comments aside: the first difference in
 * a key that may not change, as an error naming its [section] key and both
 * values; those that may change appended to changed. */
static int compare_decks(const char *old, const char *new, const char *dsp, const char *deck,
                         char *changed, size_t cap)
{
  char section[64] = "", key[64] = "";
  const char *a = old, *b = new;
  for (;;) {
    const char *ab = NULL, *ae = NULL, *bb = NULL, *be = NULL;
    int ha = next_line(&a, &ab, &ae), hb = next_line(&b, &bb, &be);
    if (!ha && !hb) return SL_OK;
    if (ha) strip_comment(ab, &ae);
    if (hb) strip_comment(bb, &be);
    const char *lb = ha ? ab : bb, *le = ha ? ae : be;
    if (*lb == '[')
      snprintf(section, sizeof section, "%.*s", (int)(le - lb), lb);
    else
      key_of(lb, le, key, sizeof key);
    if (ha && hb && ae - ab == be - bb && !memcmp(ab, bb, (size_t)(ae - ab))) continue;
    char va[256] = "(nothing)", vb[256] = "(nothing)";
    if (ha) value_of(ab, ae, va, sizeof va);
    if (hb) value_of(bb, be, vb, sizeof vb);
    char kb[64];
    if (ha && hb && key_of(bb, be, kb, sizeof kb) && !strcmp(kb, key) && may_change(section, key)) {
      size_t used = changed ? strlen(changed) : 0;
      if (changed && used < cap)
        snprintf(changed + used, cap - used, "%s%s %s %s -> %s", used ? "; " : "", section, key, va,
                 vb);
      continue;
    }
    if (ha && hb && *ab == '[')
      SL_ERROR(SL_ERR_DECK,
               "--resume: %s is not the deck of %s: the sections differ (%.*s there, %.*s "
               "here); resume needs the same deck",
               deck, dsp, (int)(ae - ab), ab, (int)(be - bb), bb);
    SL_ERROR(SL_ERR_DECK,
             "--resume: %s is not the deck of %s: %s %s differs: %s/deck.ini has %s, the deck "
             "has %s; resume needs the same deck, except " SL_RESUME_MAY_CHANGE_TEXT
             " (run it into another directory, or with --force instead of --resume to start "
             "again)",
             deck, dsp, section, key, dsp, va, vb);
  }
}

int sl_restart_resumable(const char *dir, const sl_params *p, int *done, char *changed, size_t cap)
{
  if (!dir || !p || !done) SL_ERROR(SL_ERR_INVALID, "sl_restart_resumable: NULL argument");
  if (changed && cap) changed[0] = '\0';
  char dsp[SL_TEXT_CAP(PATH_CAP)], deck[SL_TEXT_CAP(SL_PATH_CAP)];
  sl_text_printable(dsp, sizeof dsp, dir);
  sl_text_printable(deck, sizeof deck, p->deck_path);
  char path[PATH_CAP];
  SL_TRY(join(path, sizeof path, dir, "summary.json"));
  struct stat st;
  if (stat(path, &st) != 0)
    SL_ERROR(SL_ERR_DECK, "--resume: nothing to resume in %s: it has no summary.json (%s)", dsp,
             strerror(errno));
  sl_result *r = NULL;
  SL_TRY(sl_result_open(&r, dir, SL_RESULT_SUMMARY));
  const char *status = r->status;
  int rc = SL_OK;
  *done = 0;
  const char *cmd = sl_result_string(r, "command");
  if (!cmd || strcmp(cmd, "run")) {
    char csp[SL_TEXT_CAP(64)];
    sl_text_printable(csp, sizeof csp, cmd ? cmd : "(none)");
    rc = SL_SET(SL_ERR_DECK,
                "--resume: %s/summary.json says command \"%s\": that is not a result of "
                "`softlevel run`, and run --resume continues only its own (with the "
                "nonlinear solver); write the run into another directory, or replace "
                "this one with --force",
                dsp, csp);
  } else if (!strcmp(status, "ok")) {
    *done = 1;
  } else if (!status_complete(status)) {
    rc = SL_SET(SL_ERR_DECK,
                "--resume: %s/summary.json says \"%s\": that run was killed before it "
                "could close its files, so nothing in %s is complete enough to resume "
                "from; run it again with --force",
                dsp, status, dsp);
  }
  sl_result_close(&r);
  if (rc != SL_OK) return rc;

  SL_TRY(join(path, sizeof path, dir, "deck.ini"));
  sl_params *q = malloc(sizeof *q);
  if (!q) SL_ERROR(SL_ERR_NOMEM, "out of memory for a deck");
  rc = sl_deck_load(path, q);
  if (rc == SL_ERR_DECK) {
    static char why[2048];
    snprintf(why, sizeof why, "%s", sl_error_message());
    rc = SL_SET(SL_ERR_DECK, "--resume: the deck of %s cannot be read back: %s", dsp, why);
  }
  char *ta = NULL, *tb = NULL;
  if (rc == SL_OK) {
    ta = deck_text(q);
    tb = deck_text(p);
    if (!ta || !tb) rc = SL_SET(SL_ERR_NOMEM, "out of memory comparing the decks");
  }
  if (rc == SL_OK) rc = compare_decks(ta, tb, dsp, deck, changed, cap);
  if (rc != SL_OK) {
    *done = 0;
    if (changed && cap) changed[0] = '\0';
  }
  free(ta);
  free(tb);
  free(q);
  return rc;
}
