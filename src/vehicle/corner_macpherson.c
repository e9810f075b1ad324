/* Corner template "macpherson": lower control arm (revolute to the body about its two pivots),
 * ball joint to the knuckle, strut (slider) from the knuckle to the strut rod, rod to the body
 * through the top mount bushing, tie rod (fixed distance) from the steering rack to the
 * steering arm, wheel on a revolute to the knuckle (the ops: corner_strut.c). */
#include "corner_strut.h"

const frCornerOps fr_corner_macpherson_ops = {
    "macpherson",
    {"wheel_centre", "lca_front", "lca_rear", "lca_ball", "strut_top", "strut_lower",
     "tierod_inner", "tierod_outer", "arb_link"},
    "tie rod",
    "strut",
    1,
    3,
    FR_STRUT_ROLES,
    FR_STRUT_OPS,
};
