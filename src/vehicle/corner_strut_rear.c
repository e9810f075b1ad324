/* Corner template "strut_rear": the rear strut, an A-shaped lower arm (revolute to the body
 * about its two pivots) with a ball joint to the knuckle, the same strut and top mount as the
 * front, and a toe link (fixed distance) from the body to the knuckle; wheel on a revolute
 * (the ops: corner_strut.c). */
#include "corner_strut.h"

const frCornerOps fr_corner_strut_rear_ops = {
    "strut_rear",
    {"wheel_centre", "lca_front", "lca_rear", "lca_ball", "strut_top", "strut_lower", "toe_inner",
     "toe_outer", "arb_link"},
    "toe link",
    "strut",
    0,
    3,
    FR_STRUT_ROLES,
    FR_STRUT_OPS,
};
