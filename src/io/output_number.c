/* Numbers as text for the CSV writers: the bytes of printf("%.17g"), made without printf;
 * and back, for the CSV reader: strtod's double of a plain decimal, made without strtod.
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

/* "00" to "99": two digits per division. */
static const char fr_two_digits[201] = "00010203040506070809101112131415161718192021222324"
                                       "25262728293031323334353637383940414243444546474849"
                                       "50515253545556575859606162636465666768697071727374"
                                       "75767778798081828384858687888990919293949596979899";

/* The 8 digits of x < 10^8 into o[0..7]. */
static inline void fr_eight_digits(char *o, uint32_t x) {
  uint32_t hi = x / 10000, lo = x % 10000;
  memcpy(o, fr_two_digits + 2 * (hi / 100), 2);
  memcpy(o + 2, fr_two_digits + 2 * (hi % 100), 2);
  memcpy(o + 4, fr_two_digits + 2 * (lo / 100), 2);
  memcpy(o + 6, fr_two_digits + 2 * (lo % 100), 2);
}

/* The 17 digits d (10^16 <= d < 10^17) of a value with decimal exponent k, as %.17g. */
static size_t fr_fmt_digits(char *out, int neg, uint64_t d, int k) {
  char dig[17];
  uint64_t top = d / 100000000; /* 9 digits: the first, then 8 */
  dig[0] = (char)('0' + top / 100000000);
  fr_eight_digits(dig + 1, (uint32_t)(top % 100000000));
  fr_eight_digits(dig + 9, (uint32_t)(d % 100000000));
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
    /* floor((be - 1023) log10 2), k or k - 1: floor(x 78913 / 2^18) is that floor for every
       exponent of a normal double (checked against the floating product over all of them) */
    int x = (be - 1023) * 78913;
    int k = x >= 0 ? x >> 18 : -((-x + (1 << 18) - 1) >> 18);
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

/* ---- reading: a plain decimal as strtod rounds it ---- */

/* 5^q, q in [FR_P5_QMIN, FR_P5_QMAX], as T = floor(5^q 2^-t) in [2^127, 2^128): {high 64 bits,
 * low 64 bits, t}. Exact for q >= 0 (5^27 < 2^64), truncated for q < 0. */
#define FR_P5_QMIN (-80)
#define FR_P5_QMAX 27
static const struct {
  uint64_t hi, lo;
  int t;
} fr_p5[FR_P5_QMAX - FR_P5_QMIN + 1] = {
    {0x97c560ba6b0919a5ULL, 0xdccd879fc967d41aULL, -313}, /* 5^-80 */
    {0xbdb6b8e905cb600fULL, 0x5400e987bbc1c920ULL, -311}, /* 5^-79 */
    {0xed246723473e3813ULL, 0x290123e9aab23b68ULL, -309}, /* 5^-78 */
    {0x9436c0760c86e30bULL, 0xf9a0b6720aaf6521ULL, -306}, /* 5^-77 */
    {0xb94470938fa89bceULL, 0xf808e40e8d5b3e69ULL, -304}, /* 5^-76 */
    {0xe7958cb87392c2c2ULL, 0xb60b1d1230b20e04ULL, -302}, /* 5^-75 */
    {0x90bd77f3483bb9b9ULL, 0xb1c6f22b5e6f48c2ULL, -299}, /* 5^-74 */
    {0xb4ecd5f01a4aa828ULL, 0x1e38aeb6360b1af3ULL, -297}, /* 5^-73 */
    {0xe2280b6c20dd5232ULL, 0x25c6da63c38de1b0ULL, -295}, /* 5^-72 */
    {0x8d590723948a535fULL, 0x579c487e5a38ad0eULL, -292}, /* 5^-71 */
    {0xb0af48ec79ace837ULL, 0x2d835a9df0c6d851ULL, -290}, /* 5^-70 */
    {0xdcdb1b2798182244ULL, 0xf8e431456cf88e65ULL, -288}, /* 5^-69 */
    {0x8a08f0f8bf0f156bULL, 0x1b8e9ecb641b58ffULL, -285}, /* 5^-68 */
    {0xac8b2d36eed2dac5ULL, 0xe272467e3d222f3fULL, -283}, /* 5^-67 */
    {0xd7adf884aa879177ULL, 0x5b0ed81dcc6abb0fULL, -281}, /* 5^-66 */
    {0x86ccbb52ea94baeaULL, 0x98e947129fc2b4e9ULL, -278}, /* 5^-65 */
    {0xa87fea27a539e9a5ULL, 0x3f2398d747b36224ULL, -276}, /* 5^-64 */
    {0xd29fe4b18e88640eULL, 0x8eec7f0d19a03aadULL, -274}, /* 5^-63 */
    {0x83a3eeeef9153e89ULL, 0x1953cf68300424acULL, -271}, /* 5^-62 */
    {0xa48ceaaab75a8e2bULL, 0x5fa8c3423c052dd7ULL, -269}, /* 5^-61 */
    {0xcdb02555653131b6ULL, 0x3792f412cb06794dULL, -267}, /* 5^-60 */
    {0x808e17555f3ebf11ULL, 0xe2bbd88bbee40bd0ULL, -264}, /* 5^-59 */
    {0xa0b19d2ab70e6ed6ULL, 0x5b6aceaeae9d0ec4ULL, -262}, /* 5^-58 */
    {0xc8de047564d20a8bULL, 0xf245825a5a445275ULL, -260}, /* 5^-57 */
    {0xfb158592be068d2eULL, 0xeed6e2f0f0d56712ULL, -258}, /* 5^-56 */
    {0x9ced737bb6c4183dULL, 0x55464dd69685606bULL, -255}, /* 5^-55 */
    {0xc428d05aa4751e4cULL, 0xaa97e14c3c26b886ULL, -253}, /* 5^-54 */
    {0xf53304714d9265dfULL, 0xd53dd99f4b3066a8ULL, -251}, /* 5^-53 */
    {0x993fe2c6d07b7fabULL, 0xe546a8038efe4029ULL, -248}, /* 5^-52 */
    {0xbf8fdb78849a5f96ULL, 0xde98520472bdd033ULL, -246}, /* 5^-51 */
    {0xef73d256a5c0f77cULL, 0x963e66858f6d4440ULL, -244}, /* 5^-50 */
    {0x95a8637627989aadULL, 0xdde7001379a44aa8ULL, -241}, /* 5^-49 */
    {0xbb127c53b17ec159ULL, 0x5560c018580d5d52ULL, -239}, /* 5^-48 */
    {0xe9d71b689dde71afULL, 0xaab8f01e6e10b4a6ULL, -237}, /* 5^-47 */
    {0x9226712162ab070dULL, 0xcab3961304ca70e8ULL, -234}, /* 5^-46 */
    {0xb6b00d69bb55c8d1ULL, 0x3d607b97c5fd0d22ULL, -232}, /* 5^-45 */
    {0xe45c10c42a2b3b05ULL, 0x8cb89a7db77c506aULL, -230}, /* 5^-44 */
    {0x8eb98a7a9a5b04e3ULL, 0x77f3608e92adb242ULL, -227}, /* 5^-43 */
    {0xb267ed1940f1c61cULL, 0x55f038b237591ed3ULL, -225}, /* 5^-42 */
    {0xdf01e85f912e37a3ULL, 0x6b6c46dec52f6688ULL, -223}, /* 5^-41 */
    {0x8b61313bbabce2c6ULL, 0x2323ac4b3b3da015ULL, -220}, /* 5^-40 */
    {0xae397d8aa96c1b77ULL, 0xabec975e0a0d081aULL, -218}, /* 5^-39 */
    {0xd9c7dced53c72255ULL, 0x96e7bd358c904a21ULL, -216}, /* 5^-38 */
    {0x881cea14545c7575ULL, 0x7e50d64177da2e54ULL, -213}, /* 5^-37 */
    {0xaa242499697392d2ULL, 0xdde50bd1d5d0b9e9ULL, -211}, /* 5^-36 */
    {0xd4ad2dbfc3d07787ULL, 0x955e4ec64b44e864ULL, -209}, /* 5^-35 */
    {0x84ec3c97da624ab4ULL, 0xbd5af13bef0b113eULL, -206}, /* 5^-34 */
    {0xa6274bbdd0fadd61ULL, 0xecb1ad8aeacdd58eULL, -204}, /* 5^-33 */
    {0xcfb11ead453994baULL, 0x67de18eda5814af2ULL, -202}, /* 5^-32 */
    {0x81ceb32c4b43fcf4ULL, 0x80eacf948770ced7ULL, -199}, /* 5^-31 */
    {0xa2425ff75e14fc31ULL, 0xa1258379a94d028dULL, -197}, /* 5^-30 */
    {0xcad2f7f5359a3b3eULL, 0x096ee45813a04330ULL, -195}, /* 5^-29 */
    {0xfd87b5f28300ca0dULL, 0x8bca9d6e188853fcULL, -193}, /* 5^-28 */
    {0x9e74d1b791e07e48ULL, 0x775ea264cf55347dULL, -190}, /* 5^-27 */
    {0xc612062576589ddaULL, 0x95364afe032a819dULL, -188}, /* 5^-26 */
    {0xf79687aed3eec551ULL, 0x3a83ddbd83f52204ULL, -186}, /* 5^-25 */
    {0x9abe14cd44753b52ULL, 0xc4926a9672793542ULL, -183}, /* 5^-24 */
    {0xc16d9a0095928a27ULL, 0x75b7053c0f178293ULL, -181}, /* 5^-23 */
    {0xf1c90080baf72cb1ULL, 0x5324c68b12dd6338ULL, -179}, /* 5^-22 */
    {0x971da05074da7beeULL, 0xd3f6fc16ebca5e03ULL, -176}, /* 5^-21 */
    {0xbce5086492111aeaULL, 0x88f4bb1ca6bcf584ULL, -174}, /* 5^-20 */
    {0xec1e4a7db69561a5ULL, 0x2b31e9e3d06c32e5ULL, -172}, /* 5^-19 */
    {0x9392ee8e921d5d07ULL, 0x3aff322e62439fcfULL, -169}, /* 5^-18 */
    {0xb877aa3236a4b449ULL, 0x09befeb9fad487c2ULL, -167}, /* 5^-17 */
    {0xe69594bec44de15bULL, 0x4c2ebe687989a9b3ULL, -165}, /* 5^-16 */
    {0x901d7cf73ab0acd9ULL, 0x0f9d37014bf60a10ULL, -162}, /* 5^-15 */
    {0xb424dc35095cd80fULL, 0x538484c19ef38c94ULL, -160}, /* 5^-14 */
    {0xe12e13424bb40e13ULL, 0x2865a5f206b06fb9ULL, -158}, /* 5^-13 */
    {0x8cbccc096f5088cbULL, 0xf93f87b7442e45d3ULL, -155}, /* 5^-12 */
    {0xafebff0bcb24aafeULL, 0xf78f69a51539d748ULL, -153}, /* 5^-11 */
    {0xdbe6fecebdedd5beULL, 0xb573440e5a884d1bULL, -151}, /* 5^-10 */
    {0x89705f4136b4a597ULL, 0x31680a88f8953030ULL, -148}, /* 5^-9 */
    {0xabcc77118461cefcULL, 0xfdc20d2b36ba7c3dULL, -146}, /* 5^-8 */
    {0xd6bf94d5e57a42bcULL, 0x3d32907604691b4cULL, -144}, /* 5^-7 */
    {0x8637bd05af6c69b5ULL, 0xa63f9a49c2c1b10fULL, -141}, /* 5^-6 */
    {0xa7c5ac471b478423ULL, 0x0fcf80dc33721d53ULL, -139}, /* 5^-5 */
    {0xd1b71758e219652bULL, 0xd3c36113404ea4a8ULL, -137}, /* 5^-4 */
    {0x83126e978d4fdf3bULL, 0x645a1cac083126e9ULL, -134}, /* 5^-3 */
    {0xa3d70a3d70a3d70aULL, 0x3d70a3d70a3d70a3ULL, -132}, /* 5^-2 */
    {0xccccccccccccccccULL, 0xccccccccccccccccULL, -130}, /* 5^-1 */
    {0x8000000000000000ULL, 0x0000000000000000ULL, -127}, /* 5^0 */
    {0xa000000000000000ULL, 0x0000000000000000ULL, -125}, /* 5^1 */
    {0xc800000000000000ULL, 0x0000000000000000ULL, -123}, /* 5^2 */
    {0xfa00000000000000ULL, 0x0000000000000000ULL, -121}, /* 5^3 */
    {0x9c40000000000000ULL, 0x0000000000000000ULL, -118}, /* 5^4 */
    {0xc350000000000000ULL, 0x0000000000000000ULL, -116}, /* 5^5 */
    {0xf424000000000000ULL, 0x0000000000000000ULL, -114}, /* 5^6 */
    {0x9896800000000000ULL, 0x0000000000000000ULL, -111}, /* 5^7 */
    {0xbebc200000000000ULL, 0x0000000000000000ULL, -109}, /* 5^8 */
    {0xee6b280000000000ULL, 0x0000000000000000ULL, -107}, /* 5^9 */
    {0x9502f90000000000ULL, 0x0000000000000000ULL, -104}, /* 5^10 */
    {0xba43b74000000000ULL, 0x0000000000000000ULL, -102}, /* 5^11 */
    {0xe8d4a51000000000ULL, 0x0000000000000000ULL, -100}, /* 5^12 */
    {0x9184e72a00000000ULL, 0x0000000000000000ULL, -97},  /* 5^13 */
    {0xb5e620f480000000ULL, 0x0000000000000000ULL, -95},  /* 5^14 */
    {0xe35fa931a0000000ULL, 0x0000000000000000ULL, -93},  /* 5^15 */
    {0x8e1bc9bf04000000ULL, 0x0000000000000000ULL, -90},  /* 5^16 */
    {0xb1a2bc2ec5000000ULL, 0x0000000000000000ULL, -88},  /* 5^17 */
    {0xde0b6b3a76400000ULL, 0x0000000000000000ULL, -86},  /* 5^18 */
    {0x8ac7230489e80000ULL, 0x0000000000000000ULL, -83},  /* 5^19 */
    {0xad78ebc5ac620000ULL, 0x0000000000000000ULL, -81},  /* 5^20 */
    {0xd8d726b7177a8000ULL, 0x0000000000000000ULL, -79},  /* 5^21 */
    {0x878678326eac9000ULL, 0x0000000000000000ULL, -76},  /* 5^22 */
    {0xa968163f0a57b400ULL, 0x0000000000000000ULL, -74},  /* 5^23 */
    {0xd3c21bcecceda100ULL, 0x0000000000000000ULL, -72},  /* 5^24 */
    {0x84595161401484a0ULL, 0x0000000000000000ULL, -69},  /* 5^25 */
    {0xa56fa5b99019a5c8ULL, 0x0000000000000000ULL, -67},  /* 5^26 */
    {0xcecb8f27f4200f3aULL, 0x0000000000000000ULL, -65},  /* 5^27 */
};

/* w 10^-k where that is w / 5^k times 2^-k exactly (5^k divides w, k <= 27): the double
 * nearest to it, a tie to even, 1; else 0. */
static int fr_dyadic_to_double(uint64_t w, int k, double *out) {
  if (k > 27) return 0;
  uint64_t p = 1;
  for (int i = 0; i < k; i++)
    p *= 5;
  if (w % p) return 0;
  uint64_t u = w / p;
  int len = 64 - __builtin_clzll(u), sh = len > 53 ? len - 53 : 0;
  uint64_t m = u >> sh;
  if (sh) {
    uint64_t rem = u & ((1ULL << sh) - 1), half = 1ULL << (sh - 1);
    m += rem > half || (rem == half && (m & 1));
  }
  *out = ldexp((double)m, sh - k);
  return 1;
}

/* The double nearest to w 10^q (round half to even), w > 0: 1 and *out, or 0 where this
 * cannot tell (q outside the table, a result outside the normal range, or a value within
 * the table's truncation of a halfway point that is not exactly one: strtod decides those). P = (w
 * << lz) T is exact in 192 bits; for q < 0 the true product lies in [P, P + 2^64). */
static int fr_decimal_to_double(uint64_t w, int q, double *out) {
  if (q < FR_P5_QMIN || q > FR_P5_QMAX) return 0;
  int lz = __builtin_clzll(w);
  uint64_t wn = w << lz;
  frU128 lo = (frU128)wn * fr_p5[q - FR_P5_QMIN].lo, hi = (frU128)wn * fr_p5[q - FR_P5_QMIN].hi;
  /* P = hi 2^64 + lo: words p2 p1 p0 */
  uint64_t p0 = (uint64_t)lo;
  frU128 mid = (lo >> 64) + (uint64_t)hi;
  uint64_t p1 = (uint64_t)mid, p2 = (uint64_t)(hi >> 64) + (uint64_t)(mid >> 64);
  int top = (int)(p2 >> 63); /* P in [2^191, 2^192) or [2^190, 2^191) */
  int e = 190 + top + fr_p5[q - FR_P5_QMIN].t + q - lz;
  /* mantissa: the 53 bits below the top (bits 190+top .. 138+top); the round bit 137+top */
  int sh = 138 + top - 128; /* shift of the top word: 10 or 11 */
  uint64_t m = p2 >> sh;
  uint64_t rest = p2 & ((1ULL << sh) - 1); /* bits 128 .. 137+top */
  int round = (int)(rest >> (sh - 1));
  uint64_t below_hi = rest & ((1ULL << (sh - 1)) - 1); /* bits 128 .. 136+top */
  if (q < 0) {
    /* bits 64 .. 136+top all ones with the round bit clear: [P, P + 2^64) may hold the
       halfway point */
    if (!round && below_hi == (1ULL << (sh - 1)) - 1 && p1 == UINT64_MAX)
      return fr_dyadic_to_double(w, -q, out);
    m += (uint64_t)round;
  } else if (round) { /* exact: a tie when nothing below the round bit */
    int tie = below_hi == 0 && p1 == 0 && p0 == 0;
    m += tie ? (m & 1) : 1;
  }
  if (m == (1ULL << 53)) m >>= 1, e++;
  if (e < -1022 || e > 1023) return 0;
  uint64_t bits = ((uint64_t)(e + 1023) << 52) | (m & ((1ULL << 52) - 1));
  memcpy(out, &bits, sizeof *out);
  return 1;
}

int fr_parse_number(const char *s, const char **end, double *out) {
  const char *c = s;
  int neg = *c == '-';
  if (*c == '-' || *c == '+') c++;
  if (c[0] == '0' && (c[1] == 'x' || c[1] == 'X')) return 0; /* hexadecimal: strtod's */
  uint64_t w = 0;
  int nd = 0, q = 0, any = 0; /* significant digits taken, exponent, any digit seen */
  while (*c == '0')
    c++, any = 1;
  for (; *c >= '0' && *c <= '9'; c++, any = 1) {
    if (nd == 19) return 0;
    w = 10 * w + (uint64_t)(*c - '0'), nd += w != 0;
  }
  if (*c == '.') {
    c++;
    if (w == 0)
      for (; *c == '0'; c++, any = 1)
        q--;
    for (; *c >= '0' && *c <= '9'; c++, any = 1) {
      if (nd == 19) return 0;
      w = 10 * w + (uint64_t)(*c - '0'), nd += w != 0, q--;
    }
  }
  if (!any) return 0;
  if (*c == 'e' || *c == 'E') {
    const char *x = c + 1;
    int eneg = *x == '-';
    if (*x == '-' || *x == '+') x++;
    if (!(*x >= '0' && *x <= '9')) return 0;
    int ev = 0;
    for (; *x >= '0' && *x <= '9'; x++)
      if (ev < 100000) ev = 10 * ev + (*x - '0');
    q += eneg ? -ev : ev;
    c = x;
  }
  double v = 0.0;
  if (w != 0 && !fr_decimal_to_double(w, q, &v)) return 0;
  *out = neg ? -v : v;
  *end = c;
  return 1;
}
