/* Numbers as text for the CSV writers: the bytes of printf("%.17g"), made without printf.
 * The 17 significant digits come from exact integer arithmetic (the double's integer mantissa
 * times an exact power of ten, 192 bits, split at the binary point), rounded half to even as
 * glibc does; values outside the fast range (|v| below about 1e-22 or above 1e17, subnormals,
 * non-finite) go to snprintf. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "flexride/output.h"

__extension__ typedef unsigned __int128 frU128;

#define FR_P10_MAX 38 /* 10^38 < 2^127 */

/* 10^p as {high, low} 64-bit halves, p in [0, FR_P10_MAX]. */
static const uint64_t fr_p10[FR_P10_MAX + 1][2] = {
    {0x0000000000000000ULL, 0x0000000000000001ULL}, /* 1e0 */
    {0x0000000000000000ULL, 0x000000000000000aULL}, /* 1e1 */
    {0x0000000000000000ULL, 0x0000000000000064ULL}, /* 1e2 */
    {0x0000000000000000ULL, 0x00000000000003e8ULL}, /* 1e3 */
    {0x0000000000000000ULL, 0x0000000000002710ULL}, /* 1e4 */
    {0x0000000000000000ULL, 0x00000000000186a0ULL}, /* 1e5 */
    {0x0000000000000000ULL, 0x00000000000f4240ULL}, /* 1e6 */
    {0x0000000000000000ULL, 0x0000000000989680ULL}, /* 1e7 */
    {0x0000000000000000ULL, 0x0000000005f5e100ULL}, /* 1e8 */
    {0x0000000000000000ULL, 0x000000003b9aca00ULL}, /* 1e9 */
    {0x0000000000000000ULL, 0x00000002540be400ULL}, /* 1e10 */
    {0x0000000000000000ULL, 0x000000174876e800ULL}, /* 1e11 */
    {0x0000000000000000ULL, 0x000000e8d4a51000ULL}, /* 1e12 */
    {0x0000000000000000ULL, 0x000009184e72a000ULL}, /* 1e13 */
    {0x0000000000000000ULL, 0x00005af3107a4000ULL}, /* 1e14 */
    {0x0000000000000000ULL, 0x00038d7ea4c68000ULL}, /* 1e15 */
    {0x0000000000000000ULL, 0x002386f26fc10000ULL}, /* 1e16 */
    {0x0000000000000000ULL, 0x016345785d8a0000ULL}, /* 1e17 */
    {0x0000000000000000ULL, 0x0de0b6b3a7640000ULL}, /* 1e18 */
    {0x0000000000000000ULL, 0x8ac7230489e80000ULL}, /* 1e19 */
    {0x0000000000000005ULL, 0x6bc75e2d63100000ULL}, /* 1e20 */
    {0x0000000000000036ULL, 0x35c9adc5dea00000ULL}, /* 1e21 */
    {0x000000000000021eULL, 0x19e0c9bab2400000ULL}, /* 1e22 */
    {0x000000000000152dULL, 0x02c7e14af6800000ULL}, /* 1e23 */
    {0x000000000000d3c2ULL, 0x1bcecceda1000000ULL}, /* 1e24 */
    {0x0000000000084595ULL, 0x161401484a000000ULL}, /* 1e25 */
    {0x000000000052b7d2ULL, 0xdcc80cd2e4000000ULL}, /* 1e26 */
    {0x00000000033b2e3cULL, 0x9fd0803ce8000000ULL}, /* 1e27 */
    {0x00000000204fce5eULL, 0x3e25026110000000ULL}, /* 1e28 */
    {0x00000001431e0faeULL, 0x6d7217caa0000000ULL}, /* 1e29 */
    {0x0000000c9f2c9cd0ULL, 0x4674edea40000000ULL}, /* 1e30 */
    {0x0000007e37be2022ULL, 0xc0914b2680000000ULL}, /* 1e31 */
    {0x000004ee2d6d415bULL, 0x85acef8100000000ULL}, /* 1e32 */
    {0x0000314dc6448d93ULL, 0x38c15b0a00000000ULL}, /* 1e33 */
    {0x0001ed09bead87c0ULL, 0x378d8e6400000000ULL}, /* 1e34 */
    {0x0013426172c74d82ULL, 0x2b878fe800000000ULL}, /* 1e35 */
    {0x00c097ce7bc90715ULL, 0xb34b9f1000000000ULL}, /* 1e36 */
    {0x0785ee10d5da46d9ULL, 0x00f436a000000000ULL}, /* 1e37 */
    {0x4b3b4ca85a86c47aULL, 0x098a224000000000ULL}, /* 1e38 */
};

#define FR_E16 10000000000000000ULL  /* 10^16 */
#define FR_E17 100000000000000000ULL /* 10^17 */

/* round(m 2^e 10^p) to nearest, ties to even, into *q; 0 if it does not fit the fast path. */
static int fr_scaled_round(uint64_t m, int e, int p, uint64_t *q) {
  uint64_t hi64 = fr_p10[p][0], lo64 = fr_p10[p][1];
  /* N = m t = hi 2^128 + lo */
  frU128 a = (frU128)m * lo64, b = (frU128)m * hi64;
  frU128 lo = a + (b << 64);
  uint64_t hi = (uint64_t)(b >> 64) + (lo < a);
  if (e >= 0) {
    if (hi || e >= 64 || (lo >> (64 - e)) != 0) return 0;
    *q = (uint64_t)(lo << e);
    return 1;
  }
  int s = -e;
  uint64_t fl;
  int cmp; /* remainder against one half: -1, 0, 1 */
  if (s >= 192) return 0;
  if (s >= 128) {
    int r = s - 128;
    fl = r ? hi >> r : hi;
    if (r == 0) {
      frU128 half = (frU128)1 << 127;
      cmp = lo > half ? 1 : lo == half ? 0 : -1;
    } else {
      uint64_t rem = hi & ((1ULL << r) - 1), half = 1ULL << (r - 1);
      cmp = rem > half ? 1 : rem < half ? -1 : lo != 0;
    }
  } else {
    if (hi && s <= 64) return 0;
    frU128 f = (lo >> s) | (s ? ((frU128)hi << (128 - s)) : 0);
    if (f >> 64) return 0;
    fl = (uint64_t)f;
    frU128 rem = lo & (((frU128)1 << s) - 1), half = (frU128)1 << (s - 1);
    cmp = rem > half ? 1 : rem == half ? 0 : -1;
  }
  if (cmp > 0 || (cmp == 0 && (fl & 1))) fl++;
  *q = fl;
  return 1;
}

/* The 17 digits d (10^16 <= d < 10^17) of a value with decimal exponent k, as %.17g. */
static size_t fr_fmt_digits(char *out, int neg, uint64_t d, int k) {
  char dig[17];
  for (int i = 16; i >= 0; i--, d /= 10)
    dig[i] = (char)('0' + d % 10);
  int nd = 17;
  while (nd > 1 && dig[nd - 1] == '0')
    nd--;
  char *o = out;
  if (neg) *o++ = '-';
  if (k < -4 || k >= 17) {
    *o++ = dig[0];
    if (nd > 1) {
      *o++ = '.';
      memcpy(o, dig + 1, (size_t)nd - 1);
      o += nd - 1;
    }
    int x = k < 0 ? -k : k;
    *o++ = 'e';
    *o++ = k < 0 ? '-' : '+';
    if (x >= 100) *o++ = (char)('0' + x / 100);
    *o++ = (char)('0' + x / 10 % 10);
    *o++ = (char)('0' + x % 10);
  } else if (k >= 0) {
    memcpy(o, dig, (size_t)k + 1);
    o += k + 1;
    if (nd > k + 1) {
      *o++ = '.';
      memcpy(o, dig + k + 1, (size_t)(nd - k - 1));
      o += nd - k - 1;
    }
  } else {
    *o++ = '0';
    *o++ = '.';
    for (int i = 0; i < -k - 1; i++)
      *o++ = '0';
    memcpy(o, dig, (size_t)nd);
    o += nd;
  }
  *o = '\0';
  return (size_t)(o - out);
}

size_t fr_fmt_g17(double v, char *out) {
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  int neg = (int)(bits >> 63), be = (int)((bits >> 52) & 0x7ff);
  uint64_t frac = bits & ((1ULL << 52) - 1);
  if (be == 0 && frac == 0) {
    strcpy(out, neg ? "-0" : "0");
    return (size_t)neg + 1;
  }
  if (be != 0 && be != 0x7ff) {
    uint64_t m = frac | (1ULL << 52);
    int e = be - 1075;
    int k = (int)floor((double)(be - 1023) * 0.30102999566398120); /* k or k - 1 */
    for (int tries = 0; tries < 2; tries++, k++) {
      int p = 16 - k;
      uint64_t q;
      if (p < 0 || p > FR_P10_MAX || !fr_scaled_round(m, e, p, &q)) break;
      if (q >= FR_E17 && tries == 0) continue; /* k was one too small */
      if (q < FR_E16) break;                   /* not expected: leave it to printf */
      if (q == FR_E17) q = FR_E16, k++;        /* rounded up to the next decade */
      if (q >= FR_E17) break;
      return fr_fmt_digits(out, neg, q, k);
    }
  }
  int n = snprintf(out, FR_FMT_G17_MAX, "%.17g", v);
  return n > 0 ? (size_t)n : 0;
}
