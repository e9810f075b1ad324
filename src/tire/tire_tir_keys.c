/* The .tir sections and keys known to the reader (MF 5.2 / 6.1 / 6.2 and MF-Swift property
 * files), each converted key with its dimension; the coefficient sections' keys known by
 * their pattern (P/Q/R, letters, a number: PKX1, QSY1, RBX3) and the scaling factors by
 * theirs (L...). */
#include <ctype.h>
#include <string.h>

#include "tire_tir.h"
#include "tire_tir_keys.h"

static const char *const fr_tir_sections[] = {"MDI_HEADER",
                                              "UNITS",
                                              "MODEL",
                                              "DIMENSION",
                                              "OPERATING_CONDITIONS",
                                              "INERTIA",
                                              "VERTICAL",
                                              "STRUCTURAL",
                                              "CONTACT_PATCH",
                                              "INFLATION_PRESSURE_RANGE",
                                              "VERTICAL_FORCE_RANGE",
                                              "LONG_SLIP_RANGE",
                                              "SLIP_ANGLE_RANGE",
                                              "INCLINATION_ANGLE_RANGE",
                                              "SCALING_COEFFICIENTS",
                                              "LONGITUDINAL_COEFFICIENTS",
                                              "OVERTURNING_COEFFICIENTS",
                                              "LATERAL_COEFFICIENTS",
                                              "ROLLING_COEFFICIENTS",
                                              "ALIGNING_COEFFICIENTS",
                                              "TURNSLIP_COEFFICIENTS",
                                              "SHAPE",
                                              NULL};
#define FR_TIR_FIRST_COEF 15 /* the coefficient sections: 15..20 */
#define FR_TIR_SCALING 14

/* Dimensions: powers of LENGTH, FORCE, ANGLE, MASS, TIME. */
#define D_NONE                                                                                     \
  { 0, 0, 0, 0, 0 }
#define D_L                                                                                        \
  { 1, 0, 0, 0, 0 }
#define D_F                                                                                        \
  { 0, 1, 0, 0, 0 }
#define D_A                                                                                        \
  { 0, 0, 1, 0, 0 }
#define D_M                                                                                        \
  { 0, 0, 0, 1, 0 }
#define D_K                                                                                        \
  { -1, 1, 0, 0, 0 } /* stiffness F/L */
#define D_C                                                                                        \
  { -1, 1, 0, 0, 1 } /* damping F T/L */
#define D_KR                                                                                       \
  { 1, 1, -1, 0, 0 } /* rotational stiffness F L/A */
#define D_I                                                                                        \
  { 2, 0, 0, 1, 0 } /* inertia M L^2 */
#define D_HZ                                                                                       \
  { 0, 0, 0, 0, -1 } /* frequency 1/T */
#define D_V                                                                                        \
  { 1, 0, 0, 0, -1 } /* speed L/T */
#define D_ACC                                                                                      \
  { 1, 0, 0, 0, -2 } /* acceleration L/T^2 */
#define D_P                                                                                        \
  { -2, 1, 0, 0, 0 } /* pressure F/L^2 */

typedef struct frTirKey {
  int section;
  const char *key;
  signed char dim[5];
  int converted; /* 0: dimensionless (not converted) */
} frTirKey;

static const frTirKey fr_tir_keys[] = {
    {0, "FILE_TYPE", D_NONE, 0},
    {0, "FILE_VERSION", D_NONE, 0},
    {0, "FILE_FORMAT", D_NONE, 0},
    {2, "FITTYP", D_NONE, 0},
    {2, "TYRESIDE", D_NONE, 0},
    {2, "LONGVL", D_V, 1},
    {2, "VXLOW", D_V, 1},
    {2, "ROAD_INCREMENT", D_L, 1},
    {2, "ROAD_DIRECTION", D_NONE, 0},
    {2, "PROPERTY_FILE_FORMAT", D_NONE, 0},
    {2, "USE_MODE", D_NONE, 0},
    {2, "HMAX_LOCAL", D_NONE, 0},
    {2, "TIME_SWITCH_INTEG", D_NONE, 0},
    {2, "FUNCTION_NAME", D_NONE, 0},
    {2, "N_TIRE_STATES", D_NONE, 0},
    {2, "MF_VERSION", D_NONE, 0},
    {2, "SWIFT_VERSION", D_NONE, 0},
    {3, "UNLOADED_RADIUS", D_L, 1},
    {3, "WIDTH", D_L, 1},
    {3, "RIM_RADIUS", D_L, 1},
    {3, "RIM_WIDTH", D_L, 1},
    {3, "ASPECT_RATIO", D_NONE, 0},
    {4, "INFLPRES", D_P, 1},
    {4, "NOMPRES", D_P, 1},
    {5, "MASS", D_M, 1},
    {5, "IXX", D_I, 1},
    {5, "IYY", D_I, 1},
    {5, "BELT_MASS", D_M, 1},
    {5, "BELT_IXX", D_I, 1},
    {5, "BELT_IYY", D_I, 1},
    {5, "GRAVITY", D_ACC, 1},
    {6, "FNOMIN", D_F, 1},
    {6, "VERTICAL_STIFFNESS", D_K, 1},
    {6, "VERTICAL_DAMPING", D_C, 1},
    {6, "MC_CONTOUR_A", D_NONE, 0},
    {6, "MC_CONTOUR_B", D_NONE, 0},
    {6, "BREFF", D_NONE, 0},
    {6, "DREFF", D_NONE, 0},
    {6, "FREFF", D_NONE, 0},
    {6, "Q_RE0", D_NONE, 0},
    {6, "Q_V1", D_NONE, 0},
    {6, "Q_V2", D_NONE, 0},
    {6, "Q_FZ2", D_NONE, 0},
    {6, "Q_FZ3", D_NONE, 0},
    {6, "Q_FCX", D_NONE, 0},
    {6, "Q_FCY", D_NONE, 0},
    {6, "Q_FCY2", D_NONE, 0},
    {6, "Q_CAM", D_NONE, 0},
    {6, "Q_CAM1", D_NONE, 0},
    {6, "Q_CAM2", D_NONE, 0},
    {6, "Q_CAM3", D_NONE, 0},
    {6, "Q_FYS1", D_NONE, 0},
    {6, "Q_FYS2", D_NONE, 0},
    {6, "Q_FYS3", D_NONE, 0},
    {6, "PFZ1", D_NONE, 0},
    {6, "BOTTOM_OFFST", D_L, 1},
    {6, "BOTTOM_STIFF", D_K, 1},
    {6, "Q_RA1", D_NONE, 0},
    {6, "Q_RA2", D_NONE, 0},
    {6, "Q_RB1", D_NONE, 0},
    {6, "Q_RB2", D_NONE, 0},
    {7, "LONGITUDINAL_STIFFNESS", D_K, 1},
    {7, "LATERAL_STIFFNESS", D_K, 1},
    {7, "YAW_STIFFNESS", D_KR, 1},
    {7, "FREQ_LONG", D_HZ, 1},
    {7, "FREQ_LAT", D_HZ, 1},
    {7, "FREQ_YAW", D_HZ, 1},
    {7, "FREQ_WINDUP", D_HZ, 1},
    {7, "DAMP_LONG", D_NONE, 0},
    {7, "DAMP_LAT", D_NONE, 0},
    {7, "DAMP_YAW", D_NONE, 0},
    {7, "DAMP_WINDUP", D_NONE, 0},
    {7, "DAMP_RESIDUAL", D_NONE, 0},
    {7, "DAMP_VLOW", D_NONE, 0},
    {7, "Q_BVX", D_NONE, 0},
    {7, "Q_BVT", D_NONE, 0},
    {7, "PCFX1", D_NONE, 0},
    {7, "PCFX2", D_NONE, 0},
    {7, "PCFX3", D_NONE, 0},
    {7, "PCFY1", D_NONE, 0},
    {7, "PCFY2", D_NONE, 0},
    {7, "PCFY3", D_NONE, 0},
    {7, "PCMZ1", D_NONE, 0},
    {8, "Q_RA1", D_NONE, 0},
    {8, "Q_RA2", D_NONE, 0},
    {8, "Q_RB1", D_NONE, 0},
    {8, "Q_RB2", D_NONE, 0},
    {8, "ELLIPS_SHIFT", D_NONE, 0},
    {8, "ELLIPS_LENGTH", D_NONE, 0},
    {8, "ELLIPS_HEIGHT", D_NONE, 0},
    {8, "ELLIPS_ORDER", D_NONE, 0},
    {8, "ELLIPS_MAX_STEP", D_L, 1},
    {8, "ELLIPS_NWIDTH", D_NONE, 0},
    {8, "ELLIPS_NLENGTH", D_NONE, 0},
    {9, "PRESMIN", D_P, 1},
    {9, "PRESMAX", D_P, 1},
    {10, "FZMIN", D_F, 1},
    {10, "FZMAX", D_F, 1},
    {11, "KPUMIN", D_NONE, 0},
    {11, "KPUMAX", D_NONE, 0},
    {12, "ALPMIN", D_A, 1},
    {12, "ALPMAX", D_A, 1},
    {13, "CAMMIN", D_A, 1},
    {13, "CAMMAX", D_A, 1},
};

int fr_tir_section_index(const char *section) {
  for (int i = 0; fr_tir_sections[i]; i++)
    if (!strcmp(fr_tir_sections[i], section)) return i;
  return -1;
}

static const frTirKey *fr_tir_key_find(const char *section, const char *key) {
  int s = fr_tir_section_index(section);
  for (size_t i = 0; s >= 0 && i < sizeof fr_tir_keys / sizeof fr_tir_keys[0]; i++)
    if (fr_tir_keys[i].section == s && !strcmp(fr_tir_keys[i].key, key)) return &fr_tir_keys[i];
  return NULL;
}

/* An MF coefficient name: P, Q or R, one to four letters, a number (PKX1, QSY1, RBX3). */
static int fr_tir_coefficient(const char *k) {
  size_t n = 1, d = 0;
  if (k[0] != 'P' && k[0] != 'Q' && k[0] != 'R') return 0;
  while (isupper((unsigned char)k[n]) && n < 6)
    n++;
  while (isdigit((unsigned char)k[n + d]))
    d++;
  return n >= 2 && d >= 1 && d <= 2 && k[n + d] == '\0';
}

int fr_tir_key_known(const char *section, const char *key) {
  int s = fr_tir_section_index(section);
  if (s >= FR_TIR_FIRST_COEF && s < FR_TIR_FIRST_COEF + 6) return fr_tir_coefficient(key);
  if (s == FR_TIR_SCALING) return key[0] == 'L' && key[1] != '\0';
  return fr_tir_key_find(section, key) != NULL;
}

const signed char *fr_tir_key_dim(const char *section, const char *key) {
  const frTirKey *k = fr_tir_key_find(section, key);
  return k && k->converted ? k->dim : NULL;
}
