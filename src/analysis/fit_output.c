/*
 * fit_output.c - the files of `softlevel fit` (sl_fit.h, docs/fit.md) and
 * the verdict: fit.json (cJSON; non-finite numbers as null), fit.csv (%.17g),
 * best/ (a run written by the normal writer into its own locked directory),
 * profile.csv (chi-square along each free key, the others re-fitted); every
 * file through sl_output_put_file (a temporary name, renamed when complete).
 */
#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit_internal.h"
#include "sl_driver.h"
#include "sl_error.h"
#include "sl_output.h"
#include "sl_text.h"
#include "sl_mem.h"

/* The name of parameter j ("film.eta", "x_offset[2]", ...). */
static void param_name(const sl_fit *F, int j, char *buf, size_t cap)
{
  if (j < F->nfree)
    snprintf(buf, cap, "%s.%s", F->fk[j].section, F->fk[j].key);
  else if (j == F->i_t)
    snprintf(buf, cap, "t_offset");
  else if (F->i_x >= 0 && j >= F->i_x && j < F->i_x + F->nscan)
    snprintf(buf, cap, "x_offset[%d]", j - F->i_x);
  else
    snprintf(buf, cap, "h_offset[%d]", j - F->i_h);
}

/* ------------------------------------------------------------ outputs */

static cJSON *jnum(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static cJSON *jstr(const char *s)
{
  char buf[SL_TEXT_CAP(PATH_CAP)];
  sl_text_utf8(buf, sizeof buf, s);
  return cJSON_CreateString(buf);
}

int fit_write_json(const sl_fit *F, const char *dir, const double *q, const outcome *R)
{
  int np = F->np;
  cJSON *root = cJSON_CreateObject(), *a;
  if (!root) SL_ERROR(SL_ERR_NOMEM, "out of memory for fit.json");
  cJSON_AddItemToObject(root, "verdict", cJSON_CreateString(R->verdict));
  cJSON_AddItemToObject(root, "reason", cJSON_CreateString(R->reason));
  cJSON_AddItemToObject(root, "converged", cJSON_CreateBool(R->converged));
  cJSON_AddItemToObject(root, "stopped", cJSON_CreateString(R->stop));
  cJSON_AddItemToObject(root, "fit_file", jstr(F->path));
  cJSON_AddItemToObject(root, "base_deck", jstr(F->base));
  cJSON *ini = cJSON_CreateObject();
  cJSON_AddItemToObject(ini, "from", cJSON_CreateString(F->first_scan ? "first scan" : "deck"));
  cJSON_AddItemToObject(ini, "t_s", jnum(F->t_shift));
  cJSON_AddItemToObject(root, "initial", ini);
  cJSON_AddItemToObject(root, "data", a = cJSON_CreateArray());
  for (int i = 0; i < F->nfiles; i++) cJSON_AddItemToArray(a, jstr(F->files[i]));
  cJSON_AddItemToObject(root, "parameters", a = cJSON_CreateArray());
  for (int j = 0; j < F->nfree; j++) {
    const free_key *k = &F->fk[j];
    cJSON *o = cJSON_CreateObject();
    char name[128];
    param_name(F, j, name, sizeof name);
    double v = exp(q[j]), se = sqrt(R->E.cov[j * np + j]);
    cJSON_AddItemToObject(o, "name", cJSON_CreateString(name));
    cJSON_AddItemToObject(o, "unit", cJSON_CreateString(k->unit));
    cJSON_AddItemToObject(o, "value", jnum(v));
    cJSON_AddItemToObject(o, "stderr", jnum(v * se));
    cJSON_AddItemToObject(o, "log_stderr", jnum(se));
    cJSON_AddItemToObject(o, "interval_1sigma", a = cJSON_CreateArray());
    cJSON_AddItemToArray(a, jnum(exp(q[j] - se)));
    cJSON_AddItemToArray(a, jnum(exp(q[j] + se)));
    cJSON_AddItemToObject(o, "lower", jnum(k->lo));
    cJSON_AddItemToObject(o, "upper", jnum(k->hi));
    cJSON_AddItemToObject(o, "start", jnum(k->start));
    double a0 = log(k->lo), b0 = log(k->hi);
    cJSON_AddItemToObject(o, "at_bound",
                          cJSON_CreateBool(fmin(q[j] - a0, b0 - q[j]) <= 1e-3 * (b0 - a0)));
    cJSON_AddItemToArray(cJSON_GetObjectItem(root, "parameters"), o);
  }
  cJSON_AddItemToObject(root, "nuisance", a = cJSON_CreateArray());
  for (int j = F->nfree; j < np; j++) {
    cJSON *o = cJSON_CreateObject();
    char name[64];
    param_name(F, j, name, sizeof name);
    cJSON_AddItemToObject(o, "name", cJSON_CreateString(name));
    cJSON_AddItemToObject(o, "unit", cJSON_CreateString(j == F->i_t ? "s" : "m"));
    cJSON_AddItemToObject(o, "value", jnum(q[j]));
    cJSON_AddItemToObject(o, "stderr", jnum(sqrt(R->E.cov[j * np + j])));
    cJSON_AddItemToArray(a, o);
  }
  cJSON *c = cJSON_CreateObject(), *names = cJSON_CreateArray(), *m = cJSON_CreateArray();
  for (int j = 0; j < np; j++) {
    char name[128];
    param_name(F, j, name, sizeof name);
    cJSON_AddItemToArray(names, cJSON_CreateString(name));
    cJSON *row = cJSON_CreateArray();
    for (int k = 0; k < np; k++) cJSON_AddItemToArray(row, jnum(R->E.corr[j * np + k]));
    cJSON_AddItemToArray(m, row);
  }
  cJSON_AddItemToObject(c, "names", names);
  cJSON_AddItemToObject(c, "matrix", m);
  cJSON_AddItemToObject(root, "correlation", c);
  cJSON_AddItemToObject(root, "jtj_rcond", jnum(R->E.rcond * R->E.rcond));
  cJSON_AddItemToObject(root, "chi2", jnum(R->chi2));
  cJSON_AddItemToObject(root, "dof", cJSON_CreateNumber((double)R->dof));
  cJSON_AddItemToObject(root, "reduced_chi2", jnum(R->chi2 / (double)R->dof));
  cJSON_AddItemToObject(root, "model_explains_data",
                        R->explains < 0 ? cJSON_CreateNull() : cJSON_CreateBool(R->explains));
  cJSON_AddItemToObject(root, "noise_m", jnum(R->noise));
  cJSON_AddItemToObject(root, "noise", cJSON_CreateString(isnan(F->noise) ? "estimated" : "given"));
  cJSON_AddItemToObject(root, "residual_variance_m2", jnum(R->s2));
  cJSON_AddItemToObject(root, "rss_m2", jnum(R->rss));
  cJSON_AddItemToObject(root, "points", cJSON_CreateNumber((double)F->npt));
  cJSON_AddItemToObject(root, "scans", a = cJSON_CreateArray());
  for (int k = 0; k < F->nscan; k++) {
    const scan *s = &F->sc[k];
    double ss = 0;
    for (long i = s->first; i < s->first + s->n; i++) ss += pow(F->cm[i] - F->h[i], 2);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "t_s", jnum(s->t));
    cJSON_AddItemToObject(o, "points", cJSON_CreateNumber((double)s->n));
    cJSON_AddItemToObject(o, "rms_residual_m", jnum(sqrt(ss / (double)s->n)));
    cJSON_AddItemToArray(a, o);
  }
  cJSON_AddItemToObject(root, "iterations", cJSON_CreateNumber((double)R->iterations));
  cJSON_AddItemToObject(root, "runs", cJSON_CreateNumber((double)R->fit_runs));
  cJSON_AddItemToObject(root, "cpu_s", jnum(R->fit_cpu_s));
  cJSON_AddItemToObject(root, "run_cpu_s", jnum(F->run_cpu_s));
  cJSON_AddItemToObject(root, "run_equivalents",
                        jnum(F->run_cpu_s > 0 ? R->fit_cpu_s / F->run_cpu_s : NAN));
  cJSON_AddItemToObject(root, "total_runs", cJSON_CreateNumber((double)F->runs));
  cJSON_AddItemToObject(root, "total_cpu_s", jnum(R->cpu_s));
  cJSON_AddItemToObject(root, "wall_s", jnum(R->wall_s));
  cJSON_AddItemToObject(root, "jacobian",
                        cJSON_CreateString("forward differences of forward runs (step 1e-5 in "
                                           "ln value); offsets analytic"));
  cJSON_AddItemToObject(root, "version", cJSON_CreateString(SL_VERSION));
  char *text = cJSON_Print(root);
  cJSON_Delete(root);
  if (!text) SL_ERROR(SL_ERR_NOMEM, "out of memory printing fit.json");
  char path[PATH_CAP + 16];
  snprintf(path, sizeof path, "%s/fit.json", dir);
  size_t len = strlen(text);
  text[len] = '\0';
  char *t2 = realloc(text, len + 2);
  if (!t2) {
    cJSON_free(text);
    SL_ERROR(SL_ERR_NOMEM, "out of memory printing fit.json");
  }
  t2[len] = '\n';
  t2[len + 1] = '\0';
  int rc = sl_output_put_file(path, t2, len + 1);
  free(t2);
  return rc;
}

int fit_write_csv(const sl_fit *F, const char *dir)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory for fit.csv");
  fprintf(f, "scan,t_s,x_m,h_data_m,h_model_m,residual_m\n");
  for (long i = 0; i < F->npt; i++)
    fprintf(f, "%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", F->sk[i], F->sc[F->sk[i]].t, F->x[i], F->h[i],
            F->cm[i], F->cm[i] - F->h[i]);
  if (fclose(f) != 0) {
    free(buf);
    SL_ERROR(SL_ERR_NOMEM, "out of memory for fit.csv");
  }
  char path[PATH_CAP + 16];
  snprintf(path, sizeof path, "%s/fit.csv", dir);
  int rc = sl_output_put_file(path, buf, len);
  free(buf);
  return rc;
}

/* DIR/best: the best parameters' run written by the normal writer. */
int fit_write_best(sl_fit *F, const char *dir, const double *q)
{
  char path[PATH_CAP + 16];
  snprintf(path, sizeof path, "%s/best", dir);
  SL_TRY(fit_deck_at(F, q, F->p));
  sl_outdir *od = NULL;
  SL_TRY(sl_outdir_open(&od, path, 1));
  sl_driver_opts o;
  memset(&o, 0, sizeof o);
  o.outdir = od;
  F->runs++;
  int rc = sl_driver_run(F->p, &o, NULL);
  sl_outdir_close(&od);
  return rc;
}

/* The chi-square profile along each free key: the others re-fitted at 9
 * values over +-4 standard errors (inside the bounds); profile.csv. */
int fit_write_profile(sl_fit *F, const char *dir, const double *qbest, const outcome *R,
                      const sl_fit_opts *o)
{
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  if (!f) SL_ERROR(SL_ERR_NOMEM, "out of memory for profile.csv");
  fprintf(f, "key,value,ln_value,rss_m2,delta_chi2\n");
  int np = F->np, rc = SL_OK;
  double *q = malloc((size_t)np * sizeof *q), *qs = malloc((size_t)np * sizeof *qs),
         *dq = malloc((size_t)np * sizeof *dq), *uf = malloc((size_t)np * sizeof *uf);
  if (!q || !qs || !dq || !uf) rc = SL_SET(SL_ERR_NOMEM, "out of memory");
  for (int j = 0; rc == SL_OK && j < F->nfree; j++) {
    double se = sqrt(R->E.cov[j * np + j]), a = log(F->fk[j].lo), b = log(F->fk[j].hi);
    if (!isfinite(se) || se <= 0) se = (b - a) / 8;
    char name[128];
    param_name(F, j, name, sizeof name);
    for (int s = -4; rc == SL_OK && s <= 4; s++) {
      double z = fmin(fmax(qbest[j] + s * se, a), b);
      memcpy(q, qbest, (size_t)np * sizeof *q);
      q[j] = z;
      if (np > 1) {
        problem P = {F, isnan(F->noise) ? SIG_DEFAULT : F->noise, o, j, z, qs, dq, uf};
        long it;
        int conv;
        const char *why;
        rc = fit_minimise(&P, q,
                          o->maxiter > 0   ? o->maxiter
                          : F->maxiter > 0 ? F->maxiter
                                           : 50,
                          &it, &conv, &why);
      } else {
        rc = fit_eval_cached(F, q);
      }
      if (rc < 0) break;
      double rss = fit_rss(F);
      fprintf(f, "%s,%.17g,%.17g,%.17g,%.17g\n", name, exp(z), z, rss, (rss - R->rss) / R->s2);
      if (!o->quiet)
        fprintf(stderr, "fit: profile %s = %.6g: delta chi2 %.4g\n", name, exp(z),
                (rss - R->rss) / R->s2);
    }
  }
  SL_FREE_ALL(q, qs, dq, uf);
  if (fclose(f) != 0 && rc == SL_OK) rc = SL_SET(SL_ERR_NOMEM, "out of memory");
  if (rc == SL_OK) {
    char path[PATH_CAP + 16];
    snprintf(path, sizeof path, "%s/profile.csv", dir);
    rc = sl_output_put_file(path, buf, len);
  }
  free(buf);
  return rc;
}

/* The verdict of a finished minimisation (see the banner). */
static void judge_core(const sl_fit *F, const double *q, outcome *R)
{
  int np = F->np;
  char *b = R->reason_buf;
  size_t cap = sizeof R->reason_buf;
  if (!R->converged) {
    R->verdict = "not converged";
    snprintf(b, cap, "the fit did not converge: %s; fit.json holds the last iterate", R->stop);
    R->reason = b;
    return;
  }
  char na[128], nb[128];
  if (R->E.singular) {
    R->verdict = "not identifiable";
    if (R->E.zero_col >= 0) {
      param_name(F, R->E.zero_col, na, sizeof na);
      snprintf(b, cap, "J^T J is singular: the data do not depend on %s at all", na);
    } else {
      snprintf(b, cap,
               "J^T J is singular (reciprocal condition number %.3g of the scaled "
               "Jacobian's normal matrix): some combination of the parameters leaves the model "
               "unchanged",
               R->E.rcond * R->E.rcond);
    }
    R->reason = b;
    return;
  }
  for (int i = 0; i < np; i++)
    for (int j = i + 1; j < np; j++)
      if (fabs(R->E.corr[i * np + j]) > CORR_MAX) {
        param_name(F, i, na, sizeof na);
        param_name(F, j, nb, sizeof nb);
        R->verdict = "not identifiable";
        snprintf(b, cap,
                 "%s and %s are correlated by %.4f (above %.2f): the data fix a "
                 "combination of them, not each",
                 na, nb, R->E.corr[i * np + j], CORR_MAX);
        R->reason = b;
        return;
      }
  for (int j = 0; j < F->nfree; j++) {
    double se = sqrt(R->E.cov[j * np + j]), w = log(F->fk[j].hi / F->fk[j].lo);
    if (!(se <= w / 2)) {
      param_name(F, j, na, sizeof na);
      R->verdict = "not identifiable";
      snprintf(b, cap,
               "%s is not determined by the data: its standard error in ln %s, %.3g, "
               "exceeds half the width of its bounds (%.3g); the model hardly depends on it",
               na, na, se, w / 2);
      R->reason = b;
      return;
    }
  }
  for (int j = 0; j < F->nfree; j++) {
    double a = log(F->fk[j].lo), bb = log(F->fk[j].hi);
    if (fmin(q[j] - a, bb - q[j]) <= 1e-3 * (bb - a)) {
      param_name(F, j, na, sizeof na);
      R->verdict = "at a bound";
      snprintf(b, cap,
               "%s ended at its %s bound %g %s: the best value may lie beyond it (the "
               "standard errors assume an interior minimum)",
               na, q[j] - a < bb - q[j] ? "lower" : "upper", exp(q[j]), F->fk[j].unit);
      R->reason = b;
      return;
    }
  }
  R->verdict = "converged";
  R->reason = "converged; every free parameter determined by the data";
}

void fit_judge(const sl_fit *F, const double *q, outcome *R)
{
  judge_core(F, q, R);
  /* whether the model explains the data at all: chi-square against its
   * distribution for dof degrees of freedom (mean dof, deviation
   * sqrt(2 dof)), when the noise is known */
  double dof = (double)R->dof, lim = dof + 5 * sqrt(2 * dof);
  R->explains = isnan(F->noise) ? -1 : R->chi2 <= lim;
  char tail[512];
  if (R->explains < 0)
    snprintf(tail, sizeof tail,
             "the noise was estimated from the residuals (%.3g nm), so "
             "chi-square cannot say whether the model explains the data",
             1e9 * R->noise);
  else if (R->explains)
    snprintf(tail, sizeof tail,
             "chi-square %.6g for %ld degrees of freedom: the model explains "
             "the data to their noise",
             R->chi2, R->dof);
  else
    snprintf(tail, sizeof tail,
             "chi-square %.6g for %ld degrees of freedom (reduced %.3g, "
             "above %.6g): the model does NOT explain the data to the given noise of %.3g nm",
             R->chi2, R->dof, R->chi2 / dof, lim, 1e9 * F->noise);
  snprintf(R->reason_full, sizeof R->reason_full, "%s; %s", R->reason, tail);
  R->reason = R->reason_full;
}
