/*
 * format.c - doubles printed exactly as printf("%.17g") prints them, but
 * faster (sl_format.h): one profile row costs 6 conversions and a
 * 16384-cell snapshot about 10^5, which through snprintf takes ~18 ms.  The
 * fast path scales |v| by an exact power of ten in x87 long double (64-bit
 * significand), which leaves an absolute error below 2^-6 on the 17-digit
 * integer; when the fractional part lies within 1/32 of one half (or the
 * value is zero, subnormal, huge, tiny, NaN or Inf, or long double turns
 * out not to have 64 bits at run time, as under valgrind) it hands over to
 * snprintf, so every digit it prints is the correctly rounded one.
 * sl_format_shortest: the shortest %.15g / %.16g / %.17g that reads back.
 */
#include "sl_format.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 10^0 .. 10^27 are exact in a 64-bit significand (5^27 < 2^64). */
static const long double pow10_ld[28] = {1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,
                                         1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
                                         1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L,
                                         1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

/* a * 10^k with at most two roundings; |k| <= 54. */
static long double scale10(double a, int k)
{
  long double s = (long double)a;
  int m = k < 0 ? -k : k;
  if (k >= 0) {
    if (m > 27) {
      s *= pow10_ld[27];
      m -= 27;
    }
    s *= pow10_ld[m];
  } else {
    if (m > 27) {
      s /= pow10_ld[27];
      m -= 27;
    }
    s /= pow10_ld[m];
  }
  return s;
}

/* Does long double arithmetic really carry a 64-bit significand right now?
 * Checked at run time, on every call: valgrind emulates x87 with 53 bits, and
 * the x87 precision-control word can be lowered by other code. */
int sl_format_g17_fast(void)
{
  if (LDBL_MANT_DIG < 64) return 0;
  volatile long double big = 9223372036854775808.0L; /* 2^63 */
  volatile long double sum = big + 1.0L;
  return sum - big == 1.0L;
}

int sl_format_g17_with(char *buf, double v, int ld64)
{
  if (!ld64 || !isfinite(v) || v == 0.0 || fabs(v) < DBL_MIN)
    return snprintf(buf, SL_FORMAT_G17_CAP, "%.17g", v);

  const uint64_t E16 = 10000000000000000ULL, E17 = 100000000000000000ULL;
  double a = fabs(v);
  int e2;
  (void)frexp(a, &e2);
  /* X is the decimal exponent of a rounded to 17 digits: the one for which
   * round(a 10^(16-X)) lies in [10^16, 10^17).  Start from the estimate
   * floor(log10(2^(e2-1))) and correct by one if needed. */
  int X = (int)floor((e2 - 1) * 0.30102999566398120);
  uint64_t D = 0;
  int found = 0;
  for (int iter = 0; iter < 4 && !found; iter++) {
    int k = 16 - X;
    if (k > 54 || k < -54) break;
    long double s = scale10(a, k);
    long double fl = floorl(s), fr = s - fl;
    /* Too close to a rounding tie to be sure of the last digit: the error
     * bound is 10^17 2^-64 < 0.0055 after one rounding, < 0.011 after two,
     * and the margin is about three times that. */
    if (fabsl(fr - 0.5L) < (k > 27 || k < -27 ? 0.03125L : 0.015625L)) break;
    D = (uint64_t)fl + (fr > 0.5L);
    if (D < E16)
      X--;
    else if (D >= E17)
      X++;
    else
      found = 1;
  }
  if (!found) return snprintf(buf, SL_FORMAT_G17_CAP, "%.17g", v);

  /* Digits two at a time, in 32-bit arithmetic: D = hi 10^8 + lo. */
  static const char pairs[201] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  char d[17];
  uint32_t hi = (uint32_t)(D / 100000000u), lo = (uint32_t)(D % 100000000u);
  for (int i = 15; i >= 9; i -= 2) {
    memcpy(d + i, pairs + 2 * (lo % 100), 2);
    lo /= 100;
  }
  for (int i = 7; i >= 1; i -= 2) {
    memcpy(d + i, pairs + 2 * (hi % 100), 2);
    hi /= 100;
  }
  d[0] = (char)('0' + hi);
  int nd = 17; /* %g drops trailing zeros */
  while (nd > 1 && d[nd - 1] == '0') nd--;

  char *q = buf;
  if (signbit(v)) *q++ = '-';
  if (X >= -4 && X < 17) {
    if (X >= 0) {
      memcpy(q, d, (size_t)X + 1);
      q += X + 1;
      if (nd > X + 1) {
        *q++ = '.';
        memcpy(q, d + X + 1, (size_t)(nd - X - 1));
        q += nd - X - 1;
      }
    } else {
      *q++ = '0';
      *q++ = '.';
      for (int i = 0; i < -X - 1; i++) *q++ = '0';
      memcpy(q, d, (size_t)nd);
      q += nd;
    }
  } else {
    *q++ = d[0];
    if (nd > 1) {
      *q++ = '.';
      memcpy(q, d + 1, (size_t)nd - 1);
      q += nd - 1;
    }
    *q++ = 'e';
    *q++ = X < 0 ? '-' : '+';
    int ax = X < 0 ? -X : X;
    if (ax >= 100) *q++ = (char)('0' + ax / 100);
    *q++ = (char)('0' + (ax / 10) % 10);
    *q++ = (char)('0' + ax % 10);
  }
  *q = '\0';
  return (int)(q - buf);
}

int sl_format_g17(char *buf, double v) { return sl_format_g17_with(buf, v, sl_format_g17_fast()); }

int sl_format_shortest(char *buf, double v)
{
  int len = 0;
  for (int prec = 15; prec <= 17; prec++) {
    len = snprintf(buf, SL_FORMAT_SHORT_CAP, "%.*g", prec, v);
    /* NaN never compares equal: its text is the same at every precision */
    if (!isfinite(v) || strtod(buf, NULL) == v) break;
  }
  return len;
}
