/* Shared helper of the finite-element tests: a deck given as text read and assembled, each
 * step's error printed and asserted. Include after cmocka.h. */
#ifndef FE_TEST_H
#define FE_TEST_H

#include "flexbody/bdf.h"
#include "flexbody/fe.h"

static inline fbFeModel *fe_test_build(const char *text, const fbFeOptions *o) {
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_read_string(text, "t.bdf", NULL, &d, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  fbFeModel *fe = NULL;
  st = fb_fe_build(d, o, &fe, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  fb_bdf_free(d);
  return fe;
}

#endif
