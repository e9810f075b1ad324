/* Force elements of the tests read from YAML text, as a file gives them: fr_force_test_read
 * parses "e: <mapping>" (f.yaml) and reads the element of a kind into its struct. Include
 * after <cmocka.h>. */
#ifndef FLEXRIDE_TESTS_FORCE_TEST_H
#define FLEXRIDE_TESTS_FORCE_TEST_H

#include <stdio.h>
#include <string.h>

#include "vehicle_internal.h"

/* The element of kind (FR_FORCE_*) in mapping text (a flow mapping, "{rate: 3e4, ...}") into
 * elem (zeroed first; the kind's struct), its element part into *e; the reader's status, its
 * message in err. */
static inline frStatus fr_force_test_read(int kind, const char *text, void *elem, size_t size,
                                          frError *err) {
  char y[2048];
  snprintf(y, sizeof y, "e: %s\n", text);
  frDoc *doc = NULL;
  assert_int_equal(fr_doc_read_string("f.yaml", NULL, y, strlen(y), &doc, err), FR_OK);
  frCfg m;
  assert_int_equal(fr_cfg_map(fr_doc_root(doc), "e", FR_REQUIRED, &m, err), FR_OK);
  memset(elem, 0, size);
  frStatus st = FR_OK;
  switch (kind) {
  case FR_FORCE_SPRING:
    st = fr_spring_read(m, elem, err);
    break;
  case FR_FORCE_DAMPER:
    st = fr_damper_read(m, elem, err);
    break;
  case FR_FORCE_STOP:
    st = fr_stop_read(m, elem, err);
    break;
  case FR_FORCE_BUSHING:
    st = fr_bushing_read(m, elem, err);
    break;
  default:
    st = fr_arb_read(m, elem, err);
    break;
  }
  fr_doc_free(doc);
  return st;
}

#endif
