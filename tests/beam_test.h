/* The 1-D model of Kim et al. (its Table 1 parameters) as a fixture for the beam tests:
 * L = 4 m, EI = 3.5764e6 N m^2, m = 306.6 kg/m, front suspension at x = 0 and rear at
 * x = L (k_s, c_s, m_u, k_T, c_T), output points at 2.2 m and 2.85 m; no stepped region. */
#ifndef FR_TESTS_BEAM_TEST_H
#define FR_TESTS_BEAM_TEST_H

#include <string.h>

#include "flexbody/beam.h"

/* The fixture; damped != 0 adds the modal damping 1 % / 10 % / 100 % (forced response). */
static inline fbBeamModel fr_test_paper_model(int damped) {
  fbBeamModel m;
  memset(&m, 0, sizeof m);
  m.L = 4.0;
  m.EI = 3.5764e6;
  m.m = 306.60;
  m.nsupport = 2;
  m.support[0] = (fbBeamSupport){0.0, 31686.5, 2200.0, 76.279, 237901.2, 0.0};
  m.support[1] = (fbBeamSupport){4.0, 40160.0, 2500.0, 80.405, 293639.1, 0.0};
  m.npoint = 2;
  m.point_x[0] = 2.2;
  m.point_x[1] = 2.85;
  if (damped) m.zeta[0] = 0.01, m.zeta[1] = 0.1, m.zeta[2] = 1.0;
  return m;
}

/* The paper's impulse (0.01 m x 0.01 m) at 40 km/h, reached 0.1 s into the record. */
static const fbBeamRoad fr_test_road = {40.0 / 3.6, 0.01, 0.01, 0.1};

#endif
