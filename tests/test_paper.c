/*
 * test_paper.c - what `make paper` stands on, without running it (that takes
 * minutes; `make paper` is not part of `make test`):
 *
 *   - every sweep docs/paper/gen.sh makes from inputs/paper/ loads (PAPER_DRY=1:
 *     `softlevel sweep --dry-run` on each), and the companions are what gen.sh
 *     says: the rigid one has no [substrate] key but type, the linearised one
 *     both linear keys;
 *   - docs/paper/rows.awk on a small run with its rigid companion: T and tau
 *     from the deck, the local exponent as series.csv's w_exponent (and near
 *     the centred difference of its widths in ln t), the thickness dip as the minimum of h - delta
 *     next to the step, and the rigid h at the fixed dip position as the linear
 *     interpolation of the rigid profile, and both at the dip position fixed in
 *     x - each recomputed here from the files;
 *   - docs/paper/valid.awk's grades on inputs either side of each bound;
 *   - docs/paper/pair.awk (sec. 12's effect of one assumption): the width's and
 *     the dip's change between two runs, and its gaps where a width is under 4
 *     cells, recomputed here from the two runs' series.csv.
 *
 * Run from the repository root ($SOFTLEVEL_BIN names another binary).
 */
#include <criterion/criterion.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "support.h"

/* The binary under test as an absolute path (gen.sh runs elsewhere). */
static void binary(char *bin)
{
  cr_assert(realpath(bin_path(), bin), "%s not built (run `make test` from the repo root)",
            bin_path());
}

/* The file at path, which must exist (freed by the next call). */
static const char *text_of(const char *path)
{
  static char *s;
  free(s);
  s = slurp(path);
  cr_assert(s, "cannot open %s", path);
  return s;
}

Test(paper, every_sweep_and_companion_loads)
{
  char bin[PATH_MAX], *tmp = make_tmpdir();
  binary(bin);
  cr_assert_eq(sh(tmp, "PAPER_DRY=1 PAPER_WORK=%s/w bash docs/paper/gen.sh '%s'", tmp, bin), 0,
               "gen.sh failed (%s/out.txt)", tmp);
  char p[PATH_MAX];
  snprintf(p, sizeof p, "%s/w/sweeps/fig6_h120_rig.sweep", tmp);
  const char *s = text_of(p);
  cr_expect(strstr(s, "substrate.type = rigid"), "%s: no rigid type", p);
  cr_expect(!strstr(s, "substrate.mu"), "%s: a rigid companion with a modulus", p);
  snprintf(p, sizeof p, "%s/w/sweeps/exp_h395_lin.sweep", tmp);
  s = text_of(p);
  cr_expect(strstr(s, "model.mobility = linear") && strstr(s, "model.drag = linear"),
            "%s: not linearised", p);
  cr_expect(strstr(s, "film.h1 = 395 nm") && strstr(s, "film.h2 = 395 nm"),
            "%s: not h1 = h2 = 395 nm", p);
  /* the dry run of the 1.5 um layers lists the three moduli */
  snprintf(p, sizeof p, "%s/w/exp_h200.dry", tmp);
  s = text_of(p);
  cr_expect(strstr(s, ",1700000,") && strstr(s, ",600000,") && strstr(s, ",50000,"),
            "%s: moduli missing:\n%s", p, s);
  rm_tmpdir(tmp);
}

/* One block of a profiles.csv: the k-th time block (t = 0 is 0). */
static int profile(const char *path, int k, double *x, double *h, double *d, int max)
{
  FILE *f = fopen(path, "r");
  cr_assert(f, "cannot open %s", path);
  char line[512];
  int b = -1, n = 0;
  double tprev = NAN;
  while (fgets(line, sizeof line, f)) {
    double t, xx, hh, dd;
    if (sscanf(line, "%lf,%lf,%lf,%lf", &t, &xx, &hh, &dd) != 4) continue;
    if (!(t == tprev)) {
      b++;
      tprev = t;
    }
    if (b == k && n < max) {
      x[n] = xx;
      h[n] = hh;
      d[n] = dd;
      n++;
    }
  }
  fclose(f);
  return n;
}

Test(paper, rows_of_a_run_recomputed)
{
  char bin[PATH_MAX], *tmp = make_tmpdir();
  binary(bin);
  int st = sh(tmp,
              "set -e; S='%s'; D='%s'; O='--set grid.cells=1024 --set time.first=10s --set "
              "time.count=9 --set time.last=1e5s';"
              " $S run inputs/paper/fig5.deck $O -o $D/soft -q --force;"
              " $S run inputs/paper/fig5.deck $O --set substrate.type=rigid -o $D/rig -q --force "
              "2>/dev/null;"
              " awk -v dir=$D/soft -v rig=$D/rig -v set=t -v variant=v -v run=1 -f "
              "docs/paper/rows.awk $D/soft/deck.ini > $D/rows.csv",
              bin, tmp);
  cr_assert_eq(st, 0, "the runs or rows.awk failed (%s/out.txt)", tmp);
  char p[PATH_MAX];
  /* series.csv: t and w */
  double ts[16], ws[16], we[16], xlast = NAN;
  int ns = 0;
  snprintf(p, sizeof p, "%s/soft/series.csv", tmp);
  FILE *f = fopen(p, "r");
  cr_assert(f);
  char line[4096];
  while (fgets(line, sizeof line, f)) { /* t_s, w_m, 8 more, then w_exponent (11th) */
    double v[11];
    if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3],
               &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10]) == 11 &&
        v[0] > 0 && ns < 15) {
      ts[ns] = v[0];
      ws[ns] = v[1];
      we[ns] = v[10];
      xlast = v[2]; /* x_dip_m: the last output's is the paper's x_d fixed in x */
      ns++;
    }
  }
  fclose(f);
  cr_assert_eq(ns, 9);
  snprintf(p, sizeof p, "%s/rows.csv", tmp);
  f = fopen(p, "r");
  cr_assert(f);
  const double h1 = 120e-9, h2 = 120e-9, h0 = h1 + h2 / 2, gamma = 0.03, eta = 2.5e6, mu = 25e3;
  static double x[1024], h[1024], d[1024], xr[1024], hr[1024], dr[1024];
  int rows = 0;
  while (fgets(line, sizeof line, f)) {
    /* fields: 15 k, 16 t, 17 T, 18 tau, 19 w, 20 expo, 25 x_thd, 26 th_dip, 30 x_d, 32 h_d_rig */
    char *fld[40];
    int nf = 0;
    for (char *c = line, *s = line;; c++)
      if (*c == ',' || *c == '\n' || *c == '\0') {
        int end = *c != ',';
        *c = '\0';
        if (nf < 40) fld[nf++] = s;
        s = c + 1;
        if (end) break;
      }
    cr_assert(nf >= 32, "row %d: %d fields", rows + 1, nf);
    int k = atoi(fld[14]);
    double t = atof(fld[15]);
    cr_assert(k >= 1 && k <= ns && fabs(t - ts[k - 1]) <= 1e-9 * t, "row %d: k = %d, t = %g",
              rows + 1, k, t);
    cr_expect(fabs(atof(fld[16]) - gamma * pow(h0, 3) * t / eta * 1e24) <= 1e-5 * atof(fld[16]),
              "T at t = %g", t);
    cr_expect(fabs(atof(fld[17]) - 3 * mu * t / eta) <= 1e-5 * atof(fld[17]), "tau at t = %g", t);
    /* the exponent is series.csv's exact w_exponent: within the spread of the centred
     * differences over the neighbouring outputs, half a decade apart here (inside: the
     * one-sided ones at the ends are first order) */
    int a = k > 1 ? k - 2 : k - 1, c = k < ns ? k : k - 1;
    double ex = (log(ws[c]) - log(ws[a])) / (log(ts[c]) - log(ts[a]));
    if (k > 1 && k < ns)
      cr_expect(fabs(atof(fld[19]) - ex) < 0.01, "exponent at t = %g: %s, centred difference %g", t,
                fld[19], ex);
    cr_expect(fabs(atof(fld[19]) - we[k - 1]) <= 1e-6 * fabs(we[k - 1]),
              "exponent at t = %g: %s, series.csv %g", t, fld[19], we[k - 1]);
    /* the thickness dip: below h1, at most the smallest cell's thickness f0 and at least
     * f0 - |fm - fp|/4 (fm, fp its neighbours): the parabola through the three (order 2)
     * puts its vertex at most |fm - fp|/8 below f0 (curvature fm - 2 f0 + fp >= |fm - fp|);
     * the quartic through five (order 4, the paper's runs) may reach further on a dip a few
     * cells wide (1.96 |fm - fp|/8 at t = 10 s on these 1024 cells), not beyond the slope's
     * reach over the half cell, |fm - fp|/4 */
    snprintf(p, sizeof p, "%s/soft/profiles.csv", tmp);
    int n = profile(p, k, x, h, d, 1024);
    cr_assert_eq(n, 1024);
    cr_assert(fld[25][0], "no thickness dip at t = %g", t);
    double xd = atof(fld[24]), thd = atof(fld[25]), lo = INFINITY;
    int im = -1;
    for (int i = 1; i + 1 < n; i++)
      if (fabs(x[i] - xd) < 2.5 * (x[1] - x[0]) && h[i] - d[i] < lo) {
        lo = h[i] - d[i];
        im = i;
      }
    cr_assert(im > 0, "no cell near the dip at t = %g", t);
    double span = fabs((h[im - 1] - d[im - 1]) - (h[im + 1] - d[im + 1])) / 4;
    cr_expect(thd < h1 && thd <= lo + 1e-18 && thd >= lo - span - 1e-18,
              "thickness dip %.12g at t = %g, cell %.12g, bound %g", thd, t, lo, span);
    for (int i = 1; xd < 0 && i < n && x[i] < 0; i++) /* nothing thinner between it and the step */
      if (x[i] > xd + (x[1] - x[0]))
        cr_expect(h[i] - d[i] >= lo, "a thinner cell at %g, t = %g", x[i], t);
    /* the rigid h at the fixed position */
    snprintf(p, sizeof p, "%s/rig/profiles.csv", tmp);
    cr_assert_eq(profile(p, k, xr, hr, dr, 1024), 1024);
    double xf = atof(fld[29]), want = NAN;
    for (int i = 0; i + 1 < 1024; i++)
      if (xr[i] <= xf && xf <= xr[i + 1])
        want = hr[i] + (hr[i + 1] - hr[i]) * (xf - xr[i]) / (xr[i + 1] - xr[i]);
    /* rows.awk prints x_d to 10 digits: a slope of 0.01 times 1e-16 m */
    cr_expect(fabs(atof(fld[31]) - want) < 1e-16, "rigid h at x_d = %g, t = %g: %s, expected %.12g",
              xf, t, fld[31], want);
    /* h and the rigid h at x_d fixed in x (the last output's x_dip_m), and the sharp step's
     * tanh width 0 */
    cr_assert(nf >= 36, "row %d: %d fields, no h_dx_m, h_dx_rig_m, init_w_m", rows + 1, nf);
    double hs = NAN, hx = NAN;
    for (int i = 0; i + 1 < 1024; i++)
      if (x[i] <= xlast && xlast <= x[i + 1]) {
        hs = h[i] + (h[i + 1] - h[i]) * (xlast - x[i]) / (x[i + 1] - x[i]);
        hx = hr[i] + (hr[i + 1] - hr[i]) * (xlast - xr[i]) / (xr[i + 1] - xr[i]);
      }
    cr_expect(fabs(atof(fld[33]) - hs) < 1e-16, "h at fixed x_d = %g, t = %g: %s, expected %.12g",
              xlast, t, fld[33], hs);
    cr_expect(fabs(atof(fld[34]) - hx) < 1e-16, "rigid h at fixed x_d, t = %g: %s, expected %.12g",
              t, fld[34], hx);
    cr_expect(atof(fld[35]) == 0, "init_w_m of a sharp step: %s", fld[35]);
    rows++;
  }
  fclose(f);
  cr_expect_eq(rows, ns);
  rm_tmpdir(tmp);
}

/* valid.awk's grades against the bounds it states: tau 1 and 10, w/h0 1 and 3, w/dx 4 and 8
 * (Stokes rows skip the lubrication condition), on inputs either side of each bound. */
Test(paper, validity_grades)
{
  char *tmp = make_tmpdir();
  /* tau, w, h0, dx, stokes */
  static const double in[][5] = {
      {0.5, 1e-6, 1e-7, 1e-8, 0},  {5, 1e-6, 1e-7, 1e-8, 0},  {50, 1e-6, 1e-7, 1e-8, 0},
      {50, 0.5e-7, 1e-7, 1e-9, 0}, {50, 2e-7, 1e-7, 1e-9, 0}, {50, 0.5e-7, 1e-7, 1e-9, 1},
      {50, 3e-8, 1e-9, 1e-8, 0},   {50, 6e-8, 1e-9, 1e-8, 0}, {-1, 1e-6, 1e-7, 1e-8, 0}};
  enum { N = sizeof in / sizeof in[0] };
  char p[PATH_MAX];
  snprintf(p, sizeof p, "%s/in.txt", tmp);
  FILE *f = fopen(p, "w");
  cr_assert(f);
  for (int i = 0; i < N; i++) /* tau -1: a rigid row (no tau) */
    if (in[i][0] < 0)
      fprintf(f, ",%.9g,%.9g,%.9g,%d\n", in[i][1], in[i][2], in[i][3], (int)in[i][4]);
    else
      fprintf(f, "%.9g,%.9g,%.9g,%.9g,%d\n", in[i][0], in[i][1], in[i][2], in[i][3], (int)in[i][4]);
  fclose(f);
  cr_assert_eq(sh(tmp,
                  "awk -F, \"$(cat docs/paper/valid.awk)\"'{ g = vstat($1, $2, $3, $4, $5); print "
                  "g, VT, VL, VG }' "
                  "%s/in.txt > %s/grades.txt",
                  tmp, tmp),
               0, "awk failed (%s/out.txt)", tmp);
  snprintf(p, sizeof p, "%s/grades.txt", tmp);
  f = fopen(p, "r");
  cr_assert(f);
  for (int i = 0; i < N; i++) {
    int g, vt, vl, vg;
    cr_assert_eq(fscanf(f, "%d %d %d %d", &g, &vt, &vl, &vg), 4, "line %d", i + 1);
    double tau = in[i][0], wh = in[i][1] / in[i][2], wd = in[i][1] / in[i][3];
    int et = tau < 0 ? 0 : tau < 1 ? 2 : tau < 10 ? 1 : 0;
    int el = in[i][4] ? 0 : wh < 1 ? 2 : wh < 3 ? 1 : 0, eg = wd < 4 ? 2 : wd < 8 ? 1 : 0;
    int eg_ = et > el ? et : el;
    eg_ = eg_ > eg ? eg_ : eg;
    cr_expect(vt == et && vl == el && vg == eg && g == eg_,
              "case %d: grades %d (%d %d %d), expected %d (%d %d %d)", i + 1, g, vt, vl, vg, eg_,
              et, el, eg);
  }
  fclose(f);
  rm_tmpdir(tmp);
}

/* Split a CSV line in place into at most max fields (empty fields kept); returns the count. */
static int csv_fields(char *line, char **fld, int max)
{
  int nf = 0;
  for (char *c = line, *s = line;; c++)
    if (*c == ',' || *c == '\n' || *c == '\0') {
      int end = *c != ',';
      *c = '\0';
      if (nf < max) fld[nf++] = s;
      s = c + 1;
      if (end) break;
    }
  return nf;
}

/* series.csv's t, w and thickness dip (NAN where empty), t > 0 only; returns the count. */
static int series_w_dip(const char *path, double *t, double *w, double *th, int max)
{
  FILE *f = fopen(path, "r");
  cr_assert(f, "cannot open %s", path);
  char line[4096], *fld[40];
  int n = 0, cw = -1, cd = -1;
  while (fgets(line, sizeof line, f)) {
    int nf = csv_fields(line, fld, 40);
    if (cw < 0) { /* the header: columns by name */
      for (int j = 0; j < nf; j++) {
        if (!strcmp(fld[j], "w_m")) cw = j;
        if (!strcmp(fld[j], "thickness_dip_m")) cd = j;
      }
      cr_assert(cw >= 0 && cd >= 0, "%s: no w_m or thickness_dip_m column", path);
      continue;
    }
    if (atof(fld[0]) <= 0 || n >= max) continue;
    t[n] = atof(fld[0]);
    w[n] = fld[cw][0] ? atof(fld[cw]) : NAN;
    th[n] = fld[cd][0] ? atof(fld[cd]) : NAN;
    n++;
  }
  fclose(f);
  return n;
}

/* pair.awk on the wall shear's pair of Fig. 5 (1024 cells, 1 s to 1e4 s: the width at 1 s is
 * under 4 cells, a gap): dw = w_A/w_B - 1 and ddip = (th_B - th_A)/h2 at each output, against
 * the two series.csv read here. */
Test(paper, pair_effects_recomputed)
{
  char bin[PATH_MAX], *tmp = make_tmpdir();
  binary(bin);
  int st = sh(tmp,
              "set -e; S='%s'; D='%s'; O='--set grid.cells=1024 --set time.first=1s --set "
              "time.count=5 --set time.last=1e4s';"
              " $S run inputs/paper/fig5.deck $O -o $D/b -q --force 2>/dev/null;"
              " $S run inputs/paper/fig5.deck $O --set model.wall_shear=linear -o $D/a -q --force "
              "2>/dev/null;"
              " for r in a b; do awk -v dir=$D/$r -v rig=- -v set=t -v variant=$r -v run=1 -f "
              "docs/paper/rows.awk $D/$r/deck.ini > $D/$r.csv; done;"
              " awk -F, -v name=c -v what=wall -f docs/paper/valid.awk -f docs/paper/pair.awk "
              "$D/a.csv $D/b.csv > $D/pairs.csv",
              bin, tmp);
  cr_assert_eq(st, 0, "the runs, rows.awk or pair.awk failed (%s/out.txt)", tmp);
  enum { MAX = 16 };
  double ta[MAX], wa[MAX], tha[MAX], tb[MAX], wb[MAX], thb[MAX];
  char p[PATH_MAX];
  snprintf(p, sizeof p, "%s/a/series.csv", tmp);
  int na = series_w_dip(p, ta, wa, tha, MAX);
  snprintf(p, sizeof p, "%s/b/series.csv", tmp);
  int nb = series_w_dip(p, tb, wb, thb, MAX);
  cr_assert(na == 5 && nb == 5, "outputs: %d and %d, expected 5", na, nb);
  const double h2 = 120e-9, dx = 40e-6 / 1024;
  snprintf(p, sizeof p, "%s/pairs.csv", tmp);
  FILE *f = fopen(p, "r");
  cr_assert(f);
  char line[1024], *fld[16];
  int rows = 0, gaps = 0, dips = 0;
  while (fgets(line, sizeof line, f)) {
    cr_assert_eq(csv_fields(line, fld, 16), 7, "pairs.csv line %d", rows + 1);
    int k = atoi(fld[2]);
    cr_assert(k == rows + 1 && !strcmp(fld[0], "c") && !strcmp(fld[1], "wall"), "line %d: %s %s %s",
              rows + 1, fld[0], fld[1], fld[2]);
    int i = k - 1, ok = wa[i] >= 4 * dx && wb[i] >= 4 * dx; /* valid.awk: w/dx < 4 fails */
    if (!ok) {
      cr_expect(!fld[5][0] && !fld[6][0], "t = %g: widths %g and %g m, under 4 cells, not a gap",
                tb[i], wa[i], wb[i]);
      gaps++;
    } else {
      double dw = wa[i] / wb[i] - 1;
      cr_expect(fld[5][0] && fabs(atof(fld[5]) - dw) <= 1e-5 * fabs(dw) + 1e-12,
                "t = %g: dw %s, expected %.9g", tb[i], fld[5], dw);
      if (!isnan(tha[i]) && !isnan(thb[i])) {
        double dd = (thb[i] - tha[i]) / h2;
        cr_expect(fld[6][0] && fabs(atof(fld[6]) - dd) <= 1e-5 * fabs(dd) + 1e-12,
                  "t = %g: ddip %s, expected %.9g", tb[i], fld[6], dd);
        dips++;
      }
    }
    rows++;
  }
  fclose(f);
  cr_expect_eq(rows, 5);
  /* the case is chosen to have both: the gap at 1 s and dips to compare after it */
  cr_expect(gaps == 1 && dips >= 3, "%d gaps, %d dips compared", gaps, dips);
  rm_tmpdir(tmp);
}

/* measures.sh's uncertainty of secs. 7 and 9, on made-up files: nl_u (the largest |page -
 * companion| of a column over the page rows a condition selects, matched by case, effect and
 * time; the companion's extra outputs ignored) and STOKES_U's u() (|page - 8192 cells| + |page -
 * doubled quadrature|, none where a companion is unresolved), each against the value computed
 * here. */
Test(paper, uncertainty_bounds_recomputed)
{
  char *tmp = make_tmpdir(), p[PATH_MAX];
  const char *hdr = "r,mu_Pa,k,t_s,T_um4,tau,var,dw_rel,ddip_h2,dbump_h2,asym,asym_lin,"
                    "ddmax_rel,dexpo,expo,expo_lin\n";
  /* page: 2 cases x 3 outputs x 2 effects; companion: the same times (shifted values) and one
   * time in between each (wild values, which nl_u must not see) */
  static const char *cases[] = {"0.6667,25000", "0.1,rigid"}, *vars[] = {"NL", "LN"};
  char page[4096] = "", comp[8192] = "", line[256];
  double want = 0.0, at = NAN; /* the largest |d dw| (%) over the rows with k == 2, and where */
  int sel = 0;
  for (int c = 0; c < 2; c++)
    for (int k = 1; k <= 3; k++)
      for (int v = 0; v < 2; v++) {
        double t = pow(10.0, k - 1), dw = 0.01 * (c + 1) * k * (v ? -1 : 1);
        double d = 1e-4 * (1 + c + 3 * k + 7 * v) * ((c + v) % 2 ? -1 : 1);
        snprintf(line, sizeof line, "%s,%d,%.6g,1,1,%s,%.9g,0,0,0,0,0,0,0.2,0.2\n", cases[c], k, t,
                 vars[v], dw);
        strcat(page, line);
        snprintf(line, sizeof line, "%s,%d,%.6g,1,1,%s,%.9g,0,0,0,0,0,0,0.2,0.2\n", cases[c],
                 4 * k - 3, t, vars[v], dw + d);
        strcat(comp, line);
        snprintf(line, sizeof line, "%s,%d,%.6g,1,1,%s,5,0,0,0,0,0,0,0.2,0.2\n", cases[c],
                 4 * k - 1, t * 1.7, vars[v]);
        strcat(comp, line);
        if (k == 2) {
          sel++;
          if (100 * fabs(d) > want) {
            want = 100 * fabs(d);
            at = 100 * dw;
          }
        }
      }
  char *a = malloc(strlen(hdr) + strlen(page) + 1), *b = malloc(strlen(hdr) + strlen(comp) + 1);
  cr_assert(a && b);
  strcat(strcpy(a, hdr), page);
  strcat(strcpy(b, hdr), comp);
  snprintf(p, sizeof p, "%s/nl.csv", tmp);
  write_text(p, a);
  snprintf(p, sizeof p, "%s/nl_conv.csv", tmp);
  write_text(p, b);
  free(a);
  free(b);
  /* Stokes: one case, two times; at T = 1 all three resolved, at T = 10 the quadrature's
   * companion unresolved (no U) */
  snprintf(p, sizeof p, "%s/s.dat", tmp);
  write_text(p, "\"c\"\n1 2.5 0.5 1 1 -3.25 1 1\n10 1.5 0.1 1 1 0.75 1 1\n");
  snprintf(p, sizeof p, "%s/s_c8192.dat", tmp);
  write_text(p, "\"c\"\n1 2.4 0.5 1 1 -3.0 1 1\n10 1.45 0.1 1 1 0.7 1 1\n");
  snprintf(p, sizeof p, "%s/s_q2.dat", tmp);
  write_text(p, "\"c\"\n1 2.5001 0.5 1 1 -3.5 1 1\n10 NaN 0.1 1 1 NaN 1 1\n");
  /* measures.sh is bash (system() runs sh): a script of its own */
  char script[1024];
  snprintf(
      script, sizeof script,
      "set -e; WORK=%s; . docs/paper/measures.sh\n"
      "nl_u '$3 == 2' '8:100:dw (%%)' > $WORK/nlu.txt\n"
      "cd $WORK; awk \"$STOKES_U\"'END { print u(\"c\", \"s\", \"1\"), u(\"c\", \"e\", \"1\"), "
      "\"[\" u(\"c\", \"s\", \"10\") \"]\" }' s.dat s_c8192.dat s_q2.dat > su.txt\n",
      tmp);
  snprintf(p, sizeof p, "%s/t.sh", tmp);
  write_text(p, script);
  cr_assert_eq(sh(tmp, "bash %s/t.sh", tmp), 0, "measures.sh failed (%s/out.txt)", tmp);
  snprintf(p, sizeof p, "%s/nlu.txt", tmp);
  double got = NAN, gat = NAN;
  int n = -1;
  cr_assert_eq(sscanf(text_of(p), "dw (%%) %lf (at %lf) (%d page entries)", &got, &gat, &n), 3,
               "nl_u: '%s'", text_of(p));
  cr_expect_eq(n, sel, "nl_u compared %d entries, want %d", n, sel);
  cr_expect(fabs(got - want) <= 0.01 * want, "nl_u: %g, want %g", got, want);
  cr_expect(fabs(gat - at) <= 0.01 * fabs(at), "nl_u: at %g, want at %g", gat, at);
  snprintf(p, sizeof p, "%s/su.txt", tmp);
  double us, ue;
  char rest[64] = "";
  cr_assert_eq(sscanf(text_of(p), "%lf %lf %63s", &us, &ue, rest), 3, "u(): '%s'", text_of(p));
  cr_expect(fabs(us - (0.1 + 1e-4)) <= 1e-9, "u(w, 1) = %.9g, want %.9g", us, 0.1 + 1e-4);
  cr_expect(fabs(ue - (0.25 + 0.25)) <= 1e-9, "u(w/w_rigid, 1) = %.9g, want 0.5", ue);
  cr_expect(!strcmp(rest, "[]"), "u(w, 10) with the quadrature's unresolved: '%s', want none",
            rest);
  rm_tmpdir(tmp);
}

/* docs/paper.md as make paper wrote it: every resolved entry of sec. 7's Stokes table carries
 * its "± U", and each of sec. 9's four tables is followed by its uncertainty line (fails when a
 * table loses its uncertainty). */
Test(paper, stokes_and_nonlinear_tables_carry_their_uncertainty)
{
  char *doc = slurp("docs/paper.md");
  cr_assert(doc, "no docs/paper.md");
  char *s7 = strstr(doc, "\n## 7."), *s8 = strstr(doc, "\n## 8."), *s9 = strstr(doc, "\n## 9."),
       *s10 = strstr(doc, "\n## 10.");
  cr_assert(s7 && s8 && s9 && s10 && s7 < s8 && s9 < s10, "sections 7 to 10 not found");
  /* sec. 7: the rows of the table with "| case |" as header */
  char *t = strstr(s7, "\n| case |");
  cr_assert(t && t < s8, "sec. 7: no Stokes table");
  int rows = 0, entries = 0;
  for (char *l = strchr(t + 1, '\n') + 1; l < s8 && *l == '|'; l = strchr(l, '\n') + 1) {
    if (!strncmp(l, "|---", 4)) continue;
    char row[1024];
    size_t len = (size_t)(strchr(l, '\n') - l);
    cr_assert(len < sizeof row);
    memcpy(row, l, len);
    row[len] = '\0';
    int cell = 0;
    for (char *c = strtok(row, "|"); c; c = strtok(NULL, "|"), cell++) {
      if (cell < 2) continue; /* the case and the quantity */
      while (*c == ' ') c++;
      if (!strncmp(c, "unresolved", 10) || (c[0] == '-' && (c[1] == ' ' || !c[1]))) continue;
      cr_expect(strstr(c, "±"), "sec. 7, row %d: entry '%s' without its uncertainty", rows + 1, c);
      entries++;
    }
    rows++;
  }
  cr_expect(rows >= 10 && entries >= 50, "sec. 7: %d rows, %d entries with ±", rows, entries);
  char *b = strstr(t, "U is at most");
  cr_expect(b && b < s8, "sec. 7: no bound line");
  /* sec. 9: each table (a |---| line) followed, before the next heading, by its line */
  int tables = 0;
  for (char *l = strstr(s9, "\n|---"); l && l < s10; l = strstr(l + 1, "\n|---")) {
    tables++;
    char *end = l + 1;
    while (end < s10 && *end == '|') end = strchr(end, '\n') + 1;
    char *next = strstr(end, "\n#");
    if (!next || next > s10) next = s10;
    char *u = strstr(end, "uncertainty");
    cr_expect(u && u < next, "sec. 9: table %d has no uncertainty line before the next heading",
              tables);
  }
  cr_expect_eq(tables, 4, "sec. 9: %d tables, want 4", tables);
  free(doc);
}
