/*
 * result_internal.h - private to result.c (summary.json, series.csv, the
 * whole check) and result_profiles.c (profiles.csv): what they share.
 */
#ifndef RESULT_INTERNAL_H
#define RESULT_INTERNAL_H

#include <stddef.h>

#include "sl_result.h"

/* Every refusal of a directory that is not a whole result. */
#define NOT_RESULT SL_ERR_USAGE

/* dir/file into buf (NOT_RESULT when too long). */
int result_join(char *buf, size_t n, const char *dir, const char *file);

/* s without the blanks around it (in place). */
char *result_trim(char *s);

/* The refusal of a missing file path of dir (err: its errno). */
int result_cannot_open(const char *dir, const char *path, int err);

/* strtod with the end pointer; an underflow (a subnormal or zero written as
 * such) is a number, an overflow is not.  0, or -1 when s holds no number. */
int result_number(const char *s, char **end, double *v);

/* profiles.csv against summary.json and series.csv, once it is read (its
 * block times, cells and separator in r). */
int result_check_whole(sl_result *r);

/* Open r's profiles.csv as a stream (its header checked); free it. */
int result_stream_open(sl_result *r);
void result_stream_free(sl_result_stream **s);

/* profiles.csv whole into r's arrays, through the stream. */
int result_read_profiles(sl_result *r);

#endif
