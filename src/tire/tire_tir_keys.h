/* The .tir sections and keys the reader knows, with each converted key's dimension (powers of
 * LENGTH, FORCE, ANGLE, MASS, TIME), and the unit names of [UNITS] (tire_tir_keys.c). */
#ifndef FLEXRIDE_TIRE_TIR_KEYS_H
#define FLEXRIDE_TIRE_TIR_KEYS_H

typedef struct frTirUnit {
  int quantity;     /* 0 LENGTH, 1 FORCE, 2 ANGLE, 3 MASS, 4 TIME */
  const char *name; /* as [UNITS] gives it (any case) */
  double si;        /* SI per unit */
} frTirUnit;

/* 1 if key is one of section's known keys (an MF coefficient name in a coefficient section). */
int fr_tir_key_known(const char *section, const char *key);
/* The dimension of key in section (5 powers), NULL for a dimensionless or unknown key. */
const signed char *fr_tir_key_dim(const char *section, const char *key);

#endif
