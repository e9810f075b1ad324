/* The tandem elliptical cam's parameters and work (tire_cam.c; its tests reach its heights
 * through these). Not part of the public API. */
#ifndef FLEXRIDE_TIRE_CAM_H
#define FLEXRIDE_TIRE_CAM_H

#include "tire_internal.h"

/* Nodes of the cam's lift table, at v = k / FR_CAM_TABLE of the half-length. */
#define FR_CAM_TABLE 128

/* Parameters of the tandem elliptical cam (behind frTireParams.contact). */
typedef struct frTireCam {
  double shift, length, height, order; /* MF-Swift ELLIPS_SHIFT, _LENGTH, _HEIGHT, _ORDER [-] */
  double a_e, b_e, c_e, l_s;           /* derived: ellipse half-length, height [m], order [-], cam
                                          spacing [m] */
  double inv_a;                        /* 1 / a_e [1/m] */
  double lift[FR_CAM_TABLE];           /* lift at the nodes [m] */
  double lift_dv[FR_CAM_TABLE];        /* its derivative in v there [m] */
} frTireCam;

/* Slots of the cam's cache of slope points (by segment index). */
#define FR_CAM_SLOTS 64

/* Work of the cam for one tire over a run: hints and a cache, no state: the effective road
 * is the same bit for bit whatever they hold (all zero is valid). */
typedef struct frTireCamSlot {
  double g;    /* slope of a segment [-] (the key) */
  double u;    /* offset where the contour has slope g [m] */
  double lift; /* lift there [m] */
} frTireCamSlot;
typedef struct frTireCamWork {
  size_t hint[2][3]; /* per cam (front, rear): segment last found at the contour's start, centre,
                        end */
  frTireCamSlot slot[FR_CAM_SLOTS]; /* by segment index */
} frTireCamWork;

/* Height of the lowest point of one elliptical cam centred at xc on the track [m]. */
double fr_cam_height(const frTireParams *p, const frRoadTrack *t, double xc);
/* The same with the work w and the cam's segment hints hint[3] (bit for bit). */
double fr_cam_height_work(const frTireParams *p, const frRoadTrack *t, double xc, size_t hint[3],
                          frTireCamWork *w);

#endif
