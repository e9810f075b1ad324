/* Tests of flexbody/modal/modal_file.c and modal_core.c: a .fbm file written from the modes of a
 * frame reads back bit for bit; node subsets; the modes' descriptions kept through a cut and
 * the file; bad and truncated files fail with the line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/modes.h"

static const char frame[] =
    "PARAM,COUPMASS,1\nMAT1,1,2.1E11,,0.3,7850.\nPBAR,1,1,2.0E-3,8.0E-7,2.0E-6,1.5E-6\n"
    "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.5\n"
    "CBAR,1,1,1,2,0.,0.,1.\nCBAR,2,1,2,3,0.,0.,1.\nCBAR,3,1,3,4,0.,0.,1.\nCBAR,4,1,4,1,0.,0.,1.\n"
    "CONM2,5,3,,4.0,,,,\n,0.1,,0.1,,,0.1\n";

static fbModal *frame_modes(void) {
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_read_string(frame, "frame.bdf", NULL, &d, &err), FB_OK);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 8;
  fbModal *m;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  assert_true(m->checksum == d->checksum && m->checksum != 0);
  fb_fe_free(fe);
  fb_bdf_free(d);
  return m;
}

static void path_of(char *buf, size_t n, const char *name) {
  snprintf(buf, n, "%s/test_modal_file_%s", FR_BINARY_DIR, name);
}

static void test_round_trip(void **state) {
  (void)state;
  fbModal *m = frame_modes(), *r = NULL;
  char path[1024];
  path_of(path, sizeof path, "a.fbm");
  fbError err;
  assert_int_equal(fb_modal_file_write(path, m, &err), FB_OK);
  assert_int_equal(fb_modal_file_load(path, &r, &err), FB_OK);
  size_t nt = m->nrigid + m->nmode;
  assert_int_equal(r->nrigid, 6);
  assert_int_equal(r->nmode, 8);
  assert_int_equal(r->nnode, 4);
  assert_string_equal(r->method, "free");
  assert_true(r->checksum == m->checksum);
  assert_memory_equal(r->freq_hz, m->freq_hz, nt * sizeof(double));
  assert_memory_equal(r->zeta, m->zeta, nt * sizeof(double));
  assert_memory_equal(r->phi, m->phi, nt * 4 * 6 * sizeof(double));
  assert_memory_equal(r->xyz, m->xyz, 12 * sizeof(double));
  assert_memory_equal(&r->mass, &m->mass, sizeof m->mass);
  assert_true(r->ortho_mass == m->ortho_mass);
  /* a subset keeps the chosen nodes */
  int ids[2] = {3, 1};
  fbModal *s;
  assert_int_equal(fb_modal_subset(m, ids, 2, &s, &err), FB_OK);
  assert_int_equal(s->node_id[0], 3);
  assert_true(fb_modal_phi(s, 7, 1, 2) == fb_modal_phi(m, 7, 0, 2));
  int bad = 77;
  fbModal *t = NULL;
  assert_int_equal(fb_modal_subset(m, &bad, 1, &t, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "node 77"));
  fb_modal_free(s);
  /* residual modes: the optional nresidual line, read back; none written without them */
  assert_int_equal(r->nresidual, 0);
  m->nresidual = 3;
  assert_int_equal(fb_modal_file_write(path, m, &err), FB_OK);
  fb_modal_free(r);
  assert_int_equal(fb_modal_file_load(path, &r, &err), FB_OK);
  assert_int_equal(r->nresidual, 3);
  assert_int_equal(r->nmode, 8);
  assert_memory_equal(r->phi, m->phi, nt * 4 * 6 * sizeof(double));
  fb_modal_free(m);
  fb_modal_free(r);
}

/* Copy the first nlines lines of src to dst, replacing line `edit` (1-based) by `repl`. */
static void cut_file(const char *src, const char *dst, int nlines, int edit, const char *repl) {
  FILE *in = fopen(src, "r"), *out = fopen(dst, "w");
  assert_non_null(in);
  assert_non_null(out);
  char line[1024];
  for (int k = 1; k <= nlines && fgets(line, sizeof line, in); k++)
    fputs(k == edit ? repl : line, out);
  fclose(in);
  fclose(out);
}

static void expect_error(const char *path, const char *needle) {
  fbModal *m = NULL;
  fbError err;
  assert_int_equal(fb_modal_file_load(path, &m, &err), FB_ERR_INPUT);
  assert_null(m);
  if (!strstr(err.msg, needle)) print_message("'%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
}

static void test_bad_files(void **state) {
  (void)state;
  fbModal *m = frame_modes();
  char good[1024], bad[1024], want[1200];
  path_of(good, sizeof good, "b.fbm");
  path_of(bad, sizeof bad, "bad.fbm");
  fbError err;
  assert_int_equal(fb_modal_file_write(good, m, &err), FB_OK);
  /* truncated in the shapes */
  cut_file(good, bad, 40, 0, "");
  snprintf(want, sizeof want,
           "%s:41:1: shape of mode 2 at node 3: expected '2 3 T1 T2 T3 R1 R2 R3' (mode and node "
           "order), found the end of the file",
           bad);
  expect_error(bad, want);
  /* a bad frequency on line 16 (the second mode line) */
  cut_file(good, bad, 100000, 16, "2 x 0\n");
  snprintf(want, sizeof want,
           "%s:16:3: mode 2: expected '2 freq_hz zeta' (freq_hz, zeta >= 0), found 'x'", bad);
  expect_error(bad, want);
  cut_file(good, bad, 100000, 16, "3 1.5 0.01\n");
  expect_error(bad, ":16:1: mode 2: expected '2 freq_hz zeta' (freq_hz, zeta >= 0), found '3'");
  cut_file(good, bad, 100000, 16, "2 1.5 -0.01\n");
  expect_error(bad, ":16:7: mode 2: expected '2 freq_hz zeta' (freq_hz, zeta >= 0), found '-0.01'");
  cut_file(good, bad, 100000, 16, "2 1.5 0.01 7\n");
  expect_error(bad, ":16:12: mode 2: expected the end of the line, found '7'");
  cut_file(good, bad, 100000, 1, "FBM 7\n");
  expect_error(bad, ":1:5: FBM: expected version 1 or 2, found '7'");
  cut_file(good, bad, 100000, 8, "mass heavy\n");
  expect_error(bad, ":8:6: mass: expected a number, found 'heavy'");
  cut_file(good, bad, 100000, 9, "cg 1 2\n");
  expect_error(bad, ":9:7: cg: expected a number, found the end of the line");
  cut_file(good, bad, 100000, 4, "source_checksum 12g4\n");
  expect_error(bad, ":4:17: source_checksum: expected 16 hex digits, found '12g4'");
  char longl[1500];
  memset(longl, '7', sizeof longl);
  memcpy(longl, "mass ", 5);
  memcpy(longl + sizeof longl - 2, "\n", 2);
  cut_file(good, bad, 100000, 8, longl);
  expect_error(bad, ":8:1: mass: expected 'mass' and 1 number, found 'a line longer than 1022");
  longl[0] = '#';
  cut_file(good, bad, 100000, 2, longl); /* a long comment is skipped */
  fbModal *lc = NULL;
  assert_int_equal(fb_modal_file_load(bad, &lc, &err), FB_OK);
  fb_modal_free(lc);
  /* physical ranges: mass > 0, the inertia of a real body, residuals >= 0 or nan, <= 6 rigid */
  cut_file(good, bad, 100000, 8, "mass -70.5\n");
  expect_error(bad, ":8:6: mass: expected a mass > 0 [kg], found '-70.5'");
  cut_file(good, bad, 100000, 8, "mass 0\n");
  expect_error(bad, ":8:6: mass: expected a mass > 0 [kg], found '0'");
  cut_file(good, bad, 100000, 10, "inertia 1 0 0 0 1 0 0 0 3\n");
  expect_error(bad, ":10:9: inertia: expected principal moments of inertia that satisfy the "
                    "triangle inequality");
  cut_file(good, bad, 100000, 10, "inertia -1 0 0 0 1 0 0 0 1\n");
  expect_error(bad, ":10:9: inertia: expected principal moments of inertia >= 0, found '-1'");
  cut_file(good, bad, 100000, 10, "inertia 1 0.5 0 0 1 0 0 0 1\n");
  expect_error(bad, ":10:9: inertia: expected a symmetric inertia tensor");
  cut_file(good, bad, 100000, 10, "inertia 1 0 0 0 1 0 0 0 inf\n");
  expect_error(bad, ":10:25: inertia: expected a number, found 'inf'");
  cut_file(good, bad, 100000, 11, "ortho_mass -1e-3\n");
  expect_error(bad, ":11:12: ortho_mass: expected a residual >= 0 or nan, found '-1e-3'");
  cut_file(good, bad, 100000, 11, "ortho_mass inf\n");
  expect_error(bad, ":11:12: ortho_mass: expected a residual >= 0 or nan, found 'inf'");
  cut_file(good, bad, 100000, 5, "nrigid 7\n");
  expect_error(bad, ":5:8: nrigid: expected a count 0..6 (rigid-body modes), found '7'");
  cut_file(good, bad, 100000, 5, "nrigid 2.5\n");
  expect_error(bad, ":5:8: nrigid: expected a count 0..1e7, found '2.5'");
  /* an nresidual line: a count no larger than nmode, then nnode */
  cut_file(good, bad, 100000, 7, "nresidual 9\nnnode 4\n");
  expect_error(bad, ":7:11: nresidual: expected a count no larger than nmode, found '9'");
  cut_file(good, bad, 100000, 7, "nresidual 2\nnode 4\n");
  expect_error(bad, ":8:1: nnode: expected 'nnode' and 1 number, found 'node 4'");
  cut_file(good, bad, 100000, 7, "nresidual 2\nnnode 4\n");
  fbModal *nr = NULL;
  assert_int_equal(fb_modal_file_load(bad, &nr, &err), FB_OK);
  assert_int_equal(nr->nresidual, 2);
  fb_modal_free(nr);
  fbModal *r = NULL;
  assert_int_equal(fb_modal_file_load("/nonexistent/x.fbm", &r, &err), FB_ERR_INPUT);
  assert_int_equal(fb_modal_file_load("/", &r, &err), FB_ERR_INPUT); /* a folder */
  assert_non_null(strstr(err.msg, "/: cannot read: Is a directory"));
  fb_modal_free(m);
}

/* Sizes declared in the header are bounded by the file: 4703935 nodes in a 300-byte file
 * are refused before anything is allocated (this took 3.6 GB); so is a file over the limit. */
static void test_declared_sizes(void **state) {
  (void)state;
  char bad[1024];
  path_of(bad, sizeof bad, "huge.fbm");
  FILE *f = fopen(bad, "w");
  assert_non_null(f);
  fputs("FBM 1\nmethod free\nsource_checksum 0000000000000000\nnrigid 6\nnmode 10\n"
        "nnode 4703935\nmass 1\ncg 0 0 0\ninertia 1 0 0 0 1 0 0 0 1\n",
        f);
  fclose(f);
  expect_error(bad, ":6:1: nnode: expected no more modes and nodes than the file holds (16 modes "
                    "x 4703935 nodes take at least 1241838936 bytes), found 42 bytes after the "
                    "header");
  f = fopen(bad, "w");
  assert_non_null(f);
  fclose(f);
  assert_int_equal(truncate(bad, (off_t)FB_READ_MAX_MODAL + (1 << 20)), 0); /* sparse */
  expect_error(bad, "huge.fbm: expected a modal file of at most 512 MiB, found 513.0 MiB");
  remove(bad);
}

/* Descriptions made from every node survive a cut to one node and the file; a file without
 * them describes from its shapes; a bad description line fails at its line and column. */
static void test_descriptions(void **state) {
  (void)state;
  fbModal *m = frame_modes(), *cut = NULL, *r = NULL;
  fbError err;
  size_t nt = m->nrigid + m->nmode;
  assert_string_equal(m->desc[7], ""); /* none kept yet */
  fb_modal_describe_keep(m);
  char d[FB_MODAL_DESC_MAX];
  fb_modal_describe(m, 0, d, sizeof d);
  assert_string_equal(d, "rigid body");
  for (size_t j = 0; j < nt; j++)
    assert_true(m->desc[j][0] != '\0');
  int id = 3;
  assert_int_equal(fb_modal_subset(m, &id, 1, &cut, &err), FB_OK);
  char good[1024], bad[1024], want[1200];
  path_of(good, sizeof good, "d.fbm");
  path_of(bad, sizeof bad, "dbad.fbm");
  assert_int_equal(fb_modal_file_write(good, cut, &err), FB_OK);
  assert_int_equal(fb_modal_file_load(good, &r, &err), FB_OK);
  assert_int_equal(r->nnode, 1);
  FILE *f = fopen(good, "r");
  char first[16] = "";
  assert_non_null(fgets(first, sizeof first, f));
  fclose(f);
  assert_string_equal(first, "FBM 2\n"); /* version 1 readers refuse it at its first line */
  for (size_t j = 0; j < nt; j++) {
    fb_modal_describe(r, j, d, sizeof d);
    assert_string_equal(d, m->desc[j]);
  }
  /* line 31: the description of mode 2 (modes on 15-28, "descriptions" on 29) */
  cut_file(good, bad, 100000, 31, "3 rigid body\n");
  snprintf(want, sizeof want,
           "%s:31:1: description of mode 2: expected '2 TEXT' (1 to 31 printable characters), "
           "found '3'",
           bad);
  expect_error(bad, want);
  cut_file(good, bad, 100000, 31, "2 a description longer than thirty-one characters\n");
  expect_error(bad, ":31:3: description of mode 2: expected '2 TEXT'");
  cut_file(good, bad, 100000, 31, "2   \n");
  expect_error(bad, ":31:5: description of mode 2: expected '2 TEXT' (1 to 31 printable "
                    "characters), found the end of the line");
  /* a version 1 file has no descriptions */
  FILE *o = fopen(bad, "w"), *in = fopen(good, "r");
  char line[512];
  for (int k = 1; fgets(line, sizeof line, in); k++)
    fputs(k == 1 ? "FBM 1\n" : line, o);
  fclose(in), fclose(o);
  expect_error(bad, ":29:1: nodes: expected 'nodes', found 'descriptions'");
  cut_file(good, bad, 30, 0, ""); /* cut inside the section */
  expect_error(bad, ":31:1: description of mode 2: expected '2 TEXT'");
  fb_modal_free(r), fb_modal_free(cut), fb_modal_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_bad_files),
      cmocka_unit_test(test_descriptions),
      cmocka_unit_test(test_declared_sizes),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
