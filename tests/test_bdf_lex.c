/* Tests of flexbody/bdf/bdf_lex.c: free, small and large field, continuations, implicit-exponent
 * reals, INCLUDE, executive/case control, $GROUP comments, located errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "flexbody/bdf.h"

static fbBdfDeck *parse_ok(const char *text) {
  fbBdfDeck *d = NULL;
  fbError err;
  fb_error_clear(&err);
  fbStatus st = fb_bdf_read_string(text, "t.bdf", NULL, &d, &err);
  if (st != FB_OK) print_message("unexpected error: %s\n", err.msg);
  assert_int_equal(st, FB_OK);
  return d;
}

static void parse_fails(const char *text, const char *needle) {
  fbBdfDeck *d = NULL;
  fbError err;
  fb_error_clear(&err);
  assert_int_equal(fb_bdf_read_string(text, "t.bdf", NULL, &d, &err), FB_ERR_INPUT);
  assert_null(d);
  if (!strstr(err.msg, needle)) print_message("message '%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
}

/* The same two grids and bar in free, small and large field give the same deck. */
static void test_field_formats(void **state) {
  (void)state;
  const char *small = "GRID           1       0     0.0     0.0     0.0\n"
                      "GRID           2           1.5-1     2.0 -3.25+1\n"
                      "CBAR          10       1       1       2     0.0     1.0     0.0\n"
                      "PBAR           1       1     2.0     3.0     4.0     5.0\n"
                      "MAT1           1  2.1+11             0.3  7850.0\n";
  const char *free_ = "GRID,1,0,0.0,0.0,0.0\nGRID,2,,.15,2.,-32.5\nCBAR,10,1,1,2,0.,1.,0.\n"
                      "PBAR,1,1,2.,3.,4.,5.\nMAT1,1,2.1e11,,0.3,7850.\n";
  const char *large = "GRID*                  1               0             0.0             0.0\n"
                      "*                    0.0\n"
                      "GRID*                  2                          1.5D-1             2.0\n"
                      "*                -3.25+1\n"
                      "CBAR          10       1       1       2     0.0     1.0     0.0\n"
                      "PBAR           1       1     2.0     3.0     4.0     5.0\n"
                      "MAT1           1  2.1+11             0.3  7850.0\n";
  const char *texts[3] = {small, free_, large};
  for (int k = 0; k < 3; k++) {
    fbBdfDeck *d = parse_ok(texts[k]);
    assert_int_equal(d->ngrid, 2);
    assert_int_equal(d->grids[1].id, 2);
    assert_true(d->grids[1].x[0] == 0.15 && d->grids[1].x[1] == 2.0 && d->grids[1].x[2] == -32.5);
    assert_int_equal(d->nbeam, 1);
    assert_int_equal(d->beams[0].gb, 2);
    assert_true(d->beams[0].v[1] == 1.0);
    assert_true(d->mats[0].E == 2.1e11);
    assert_true(fabs(d->mats[0].G - 2.1e11 / 2.6) < 1.0);
    fb_bdf_free(d);
  }
}

static void test_continuations(void **state) {
  (void)state;
  /* '+' markers, a blank-first-field continuation, and a free-field continuation */
  const char *t = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\n"
                  "CONM2          1       1       0     2.0     0.1                     +C1\n"
                  "+C1         1.0             2.0                     3.0\n"
                  "RBE2           5       1  123456       2\n"
                  "                3\n"
                  "CONM2,2,2,,1.0\n,4.0,,5.0,,,6.0\n";
  fbBdfDeck *d = parse_ok(t);
  assert_int_equal(d->nconm2, 2);
  assert_true(d->conm2s[0].m == 2.0 && d->conm2s[0].off[0] == 0.1);
  assert_true(d->conm2s[0].inertia[0] == 1.0 && d->conm2s[0].inertia[2] == 2.0);
  assert_true(d->conm2s[0].inertia[5] == 3.0);
  assert_true(d->conm2s[1].inertia[0] == 4.0 && d->conm2s[1].inertia[5] == 6.0);
  assert_int_equal(d->rbe2s[0].ndep, 2);
  assert_int_equal(d->rbe2s[0].dep[1], 3);
  fb_bdf_free(d);
}

static void test_reals(void **state) {
  (void)state;
  const char *t = "GRID,1,,2.59-3,1.+7,-1.5D2\nGRID,2,,.5,5.,-2.E-2\n";
  fbBdfDeck *d = parse_ok(t);
  assert_true(d->grids[0].x[0] == 2.59e-3 && d->grids[0].x[1] == 1e7);
  assert_true(d->grids[0].x[2] == -150.0);
  assert_true(d->grids[1].x[0] == 0.5 && d->grids[1].x[1] == 5.0 && d->grids[1].x[2] == -0.02);
  fb_bdf_free(d);
  parse_fails("GRID,1,,1.2.3\n",
              "t.bdf:1:9: GRID field 4 (X): expected a real number, found '1.2.3'");
}

static void test_control_and_groups(void **state) {
  (void)state;
  const char *t =
      "SOL 103\nCEND\nTITLE = x\nSPCFORCES = ALL\nSPC = 7\nMETHOD(STRUCTURE) = 3\n"
      "BEGIN BULK\nGRID,1,,0.,0.,0.\nSPC1,7,123,1\nEIGRL,3,,,2\n$GROUP STRUT_FL\nGRID,2,,1.,0.,0.\n"
      "CELAS2,1,10.,1,1,2,1\n$ END GROUP\nCELAS2,2,10.,1,2,2,2\nENDDATA\nGARBAGE\n";
  fbBdfDeck *d = parse_ok(t);
  /* the same input cut short of ENDDATA: truncated */
  char cut[512];
  snprintf(cut, sizeof cut, "%.*s", (int)(strstr(t, "ENDDATA") - t), t);
  parse_fails(cut, "t.bdf:16:1: BEGIN BULK: expected ENDDATA, found the end of the file");
  assert_int_equal(d->case_spc, 7);
  assert_int_equal(d->case_method, 3);
  assert_int_equal(d->ngroup, 1);
  assert_string_equal(d->groups[0].name, "STRUT_FL");
  assert_int_equal(d->springs[0].group, 0);
  assert_int_equal(d->springs[1].group, -1);
  assert_int_equal(fb_bdf_group_index(d, "strut_fl"), 0);
  fb_bdf_free(d);
  parse_fails("$GROUP A\nGRID,1\n", "$GROUP A is not closed");
  parse_fails("$END GROUP\n", "t.bdf:1:1: $END GROUP without an open $GROUP");
}

/* Executive and case control as real decks have them: statements without effect skipped
 * (ASSIGN continued, TIME, titles, SET continued, ECHO), SOL read, SUBCASE selections over
 * the global ones, abbreviations (DISP, SPCF), plot sections skipped, output requests listed
 * once, a case control PARAM read as the bulk card; anything else refused at line:col. */
static void test_case_control(void **state) {
  (void)state;
  const char *bulk = "BEGIN BULK\nGRID,1,,0.,0.,0.\nSPC1,2,123,1\nSPC1,7,123,1\nEIGRL,3,,,2\n"
                     "EIGRL,4,,,5\nENDDATA\n";
  char t[2048];
  snprintf(t, sizeof t,
           "NASTRAN SYSTEM(151)=1\nID a,b\nASSIGN OUTPUT2='x.op2',\n  UNIT=12\nSOL SEMODES\n"
           "TIME 5\nDIAG 8\nCEND\nTITLE = SPC = 5 in a title\nECHO = NONE\nSPC = 2\n"
           "METHOD = 3\nSET 1 = 1,\n  SPC, 3\nPARAM,POST,-1\nSUBCASE 10\n  SPC = 7\n"
           "  DISP(PLOT) = ALL\n  SPCF = ALL\n  STRESS = 1\n  DISP = 1\nOUTPUT(XYPLOT)\n"
           "XYPLOT DISP / 1(T1)\nFOO BAR\n%s",
           bulk);
  fbBdfDeck *d = parse_ok(t);
  assert_int_equal(d->sol, 103);
  assert_int_equal(d->case_spc, 7);    /* the subcase's */
  assert_int_equal(d->case_method, 3); /* the global one */
  assert_int_equal(d->case_spc_at.line, 17);
  assert_int_equal(d->case_method_at.line, 12);
  assert_string_equal(d->ignored_params, "POST");
  assert_string_equal(d->ignored_control, "DISPLACEMENT, SPCFORCES, STRESS, OUTPUT(XYPLOT)");
  fb_bdf_free(d);
  /* no case control selection: none */
  snprintf(t, sizeof t, "SOL 103\nCEND\n%s", bulk);
  d = parse_ok(t);
  assert_int_equal(d->case_spc, 0);
  assert_int_equal(d->case_method, 0);
  fb_bdf_free(d);
  static const struct {
    const char *ctl, *msg;
  } bad[] = {
      {"SOL 103\nALTER 'x'\nCEND\n", "t.bdf:2:1: executive control: expected a statement "
                                     "without effect on the model"},
      {"SOL 200\nCEND\n", "t.bdf:1:5: SOL: expected 103 or SEMODES"},
      {"CEND\n  MPC = 4\n", "t.bdf:2:3: case control: expected a statement flexride reads (SPC, "
                            "METHOD, SUBCASE, PARAM) or skips (titles, ECHO, SET, output "
                            "requests), found 'MPC' (MPC equations unsupported)"},
      {"CEND\nSUPORT1 = 3\n", "t.bdf:2:1: case control: expected a statement flexride reads"},
      {"CEND\nSPC = ALL\n", "t.bdf:2:7: case control SPC: expected a set id > 0, found 'ALL'"},
      {"CEND\nSPC = 0\n", "t.bdf:2:7: case control SPC: expected a set id > 0, found '0'"},
      {"CEND\nSPC = 5\n", "t.bdf:2: case control SPC = 5: expected an SPC or SPC1 set 5"},
      {"CEND\nMETHOD = 9\n", "t.bdf:2: case control METHOD = 9: expected an EIGRL 9"},
      {"CEND\nSUBCASE 1\nSPC = 2\nSUBCASE 2\nSPC = 7\n",
       "t.bdf:4:1: SUBCASE 2: expected the SPC and METHOD of the first SUBCASE (SPC 2, METHOD 0"},
      {"CEND\nPARAM,WTMASS,0.\n", "t.bdf:2:14: PARAM field 3 (V1): expected a factor > 0"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(t, sizeof t, "%s%s", bad[i].ctl, bulk);
    parse_fails(t, bad[i].msg);
  }
  /* a title ending in a comma continues nothing: the SPC below it is read */
  snprintf(t, sizeof t, "CEND\nTITLE = beam, free,\nSPC = 2\n%s", bulk);
  d = parse_ok(t);
  assert_int_equal(d->case_spc, 2);
  fb_bdf_free(d);
  /* subcases that agree are one set of modes */
  snprintf(t, sizeof t, "CEND\nSPC = 2\nSUBCASE 1\nMETHOD = 4\nSUBCASE 2\nMETHOD = 4\n%s", bulk);
  d = parse_ok(t);
  assert_int_equal(d->case_spc, 2);
  assert_int_equal(d->case_method, 4);
  fb_bdf_free(d);
}

static void write_file(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}

static void test_include(void **state) {
  (void)state;
  char dir[512], sub[600], top[700], inc[700], inc2[700];
  snprintf(dir, sizeof dir, "%s/test_bdf_lex", FR_BINARY_DIR);
  snprintf(sub, sizeof sub, "%s/sub", dir);
  mkdir(dir, 0777);
  mkdir(sub, 0777);
  snprintf(top, sizeof top, "%s/top.bdf", dir);
  snprintf(inc, sizeof inc, "%s/a.blk", sub);
  snprintf(inc2, sizeof inc2, "%s/b.blk", sub);
  write_file(top, "CEND\nBEGIN BULK\nGRID,1,,0.,0.,0.\nINCLUDE 'sub/a.blk'\nENDDATA\n");
  write_file(inc, "GRID,2,,1.,0.,0.\nINCLUDE 'b.blk'\n");
  write_file(inc2, "$ comment\nGRID,3,,2.,0.,0.\n");
  fbBdfDeck *d = NULL;
  fbError err;
  assert_int_equal(fb_bdf_load(top, &d, &err), FB_OK);
  assert_int_equal(d->ngrid, 3);
  uint64_t c1 = d->checksum;
  fb_bdf_free(d);
  write_file(inc2, "$ comment\nGRID,3,,2.,0.,0.\nGRID,4,,2.,0.,x\n");
  assert_int_equal(fb_bdf_load(top, &d, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "sub/b.blk:3:"));
  write_file(inc2, "GRID,3,,2.,0.,1.\n");
  assert_int_equal(fb_bdf_load(top, &d, &err), FB_OK);
  assert_true(d->checksum != c1); /* the checksum covers included files */
  fb_bdf_free(d);
  write_file(inc, "GRID,2,,1.,0.,0.\nINCLUDE 'missing.blk'\n");
  /* a file that cannot be read is bad input: a missing INCLUDE, deck or a folder as deck */
  assert_int_equal(fb_bdf_load(top, &d, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "a.blk:2:1: INCLUDE:"));
  assert_non_null(strstr(err.msg, "missing.blk: cannot open: No such file"));
  assert_int_equal(fb_bdf_load("/nonexistent/x.bdf", &d, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "/nonexistent/x.bdf: cannot open"));
  assert_int_equal(fb_bdf_load(sub, &d, &err), FB_ERR_INPUT);
  assert_null(d);
  assert_non_null(strstr(err.msg, "sub: cannot read: Is a directory"));
}

/* INCLUDE in the executive and the case control (nested, each relative to its including
 * file), an included case control going on into the bulk data; errors located in the
 * included file; the checksum covers every included file's bytes. */
static void test_include_control(void **state) {
  (void)state;
  char dir[512], p[6][700];
  snprintf(dir, sizeof dir, "%s/test_bdf_lex_ctl", FR_BINARY_DIR);
  mkdir(dir, 0777);
  snprintf(p[0], sizeof p[0], "%s/case", dir);
  mkdir(p[0], 0777);
  snprintf(p[0], sizeof p[0], "%s/main.dat", dir);
  snprintf(p[1], sizeof p[1], "%s/exec.inc", dir);
  snprintf(p[2], sizeof p[2], "%s/case/case.inc", dir);
  snprintf(p[3], sizeof p[3], "%s/case/meth.inc", dir);
  snprintf(p[4], sizeof p[4], "%s/case/bulk.bdf", dir);
  snprintf(p[5], sizeof p[5], "%s/self.inc", dir);
  write_file(p[0], "SOL 103\nINCLUDE 'exec.inc'\nCEND\nTITLE = t\nINCLUDE 'case/case.inc'\n"
                   "EIGRL,4,,,2\nENDDATA\n");
  write_file(p[1], "TIME 10\nDIAG 8\n");
  write_file(p[2], "SUBCASE 1\n  SPC = 3\n  INCLUDE 'meth.inc'\nBEGIN BULK\nINCLUDE 'bulk.bdf'\n");
  write_file(p[3], "  METHOD = 4\n");
  write_file(p[4], "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCELAS2,1,1.,1,1,2,1\nSPC1,3,1,1\n");
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_load(p[0], &d, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  assert_int_equal(d->sol, 103);
  assert_int_equal(d->case_spc, 3);
  assert_int_equal(d->case_method, 4);
  assert_non_null(strstr(d->case_method_at.file, "case/meth.inc"));
  assert_int_equal(d->ngrid, 2);
  assert_int_equal(d->nfiles, 5);
  uint64_t c1 = d->checksum;
  fb_bdf_free(d);
  write_file(p[3], "  METHOD = 4 $ the modes\n"); /* a comment: another checksum */
  assert_int_equal(fb_bdf_load(p[0], &d, &err), FB_OK);
  assert_true(d->checksum != c1);
  fb_bdf_free(d);
  write_file(p[3], "  METHOD = x\n");
  assert_int_equal(fb_bdf_load(p[0], &d, &err), FB_ERR_INPUT);
  print_message("%s\n", err.msg);
  assert_non_null(
      strstr(err.msg, "case/meth.inc:1:12: case control METHOD: expected a set id > 0"));
  write_file(p[3], "  METHOD = 4\n");
  write_file(p[1], "TIME 10\nCOMPILE SEMODES\n");
  assert_int_equal(fb_bdf_load(p[0], &d, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "exec.inc:2:1: executive control: expected a statement"));
  write_file(p[1], "INCLUDE 'self.inc'\n");
  write_file(p[5], "INCLUDE 'self.inc'\n");
  assert_int_equal(fb_bdf_load(p[0], &d, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "self.inc:1:1: INCLUDE nested deeper than 16"));
  assert_null(d);
}

static void test_errors(void **state) {
  (void)state;
  parse_fails("GRID,1,,0.,0.,0.\nCHEXA,1,1,1,2,3,4\n",
              "t.bdf:2:1: unsupported bulk data card 'CHEXA'");
  parse_fails("+CONT   1.0\n", "t.bdf:1:1: continuation line without a card");
  parse_fails("GRID,1,,0.,0.,0.\nGRID,1,,1.,0.,0.\n", "GRID 1 defined twice");
  parse_fails("CBAR,1,1,1,2,0.,1.,0.\n",
              "t.bdf:1:10: CBAR 1 field 4 (GA): expected a defined GRID, found 1");
  parse_fails("GRID,1,,0.,0.,0.,,7\n", "GRID field 8 (PS): expected DOF digits");
  parse_fails("GRID    1.5\n", "t.bdf:1:9: GRID field 2 (ID): expected an integer, found '1.5'");
  /* a truncated CBAR (orientation missing) */
  parse_fails("GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCBAR,1,1,1,2\n",
              "t.bdf:3:14: CBAR field 6 (X): expected a real number, found 'blank'");
}

/* Lines past the line buffer: trailing tabs (each expanded to an 8-column stop) are blanks
 * and dropped, so the card reads (this wrote past the buffer before); data past it is refused
 * with the line and column; a deck larger than the limit is refused unread. */
static void test_long_lines(void **state) {
  (void)state;
  size_t n = 9000;
  char *deck = malloc(64 + n);
  assert_non_null(deck);
  strcpy(deck, "GRID,1,,0.,0.,0.");
  memset(deck + strlen(deck), '\t', n);
  strcpy(deck + 16 + n, "\nGRID,2,,1.,0.,0.\n");
  fbBdfDeck *d = NULL;
  fbError err;
  assert_int_equal(fb_bdf_read_string(deck, "t.bdf", NULL, &d, &err), FB_OK);
  assert_int_equal(d->ngrid, 2);
  fb_bdf_free(d);
  memset(deck + 16, ' ', n);
  deck[16 + n - 1] = '7';
  parse_fails(deck, "t.bdf:1:4096: expected a line of at most 4095 columns (tabs expanded to "
                    "8-column stops), found a longer one");
  memset(deck, '$', 16 + n); /* a long comment line is no error */
  assert_int_equal(fb_bdf_read_string(deck, "t.bdf", NULL, &d, &err), FB_OK);
  fb_bdf_free(d);
  free(deck);
  char big[1024];
  snprintf(big, sizeof big, "%s/test_bdf_lex_big.bdf", FR_BINARY_DIR);
  FILE *f = fopen(big, "w");
  assert_non_null(f);
  fclose(f);
  assert_int_equal(truncate(big, (off_t)FB_READ_MAX_DECK + (1 << 20)),
                   0); /* sparse: no disk used */
  assert_int_equal(fb_bdf_load(big, &d, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "test_bdf_lex_big.bdf: expected a NASTRAN deck of at most 256 "
                                  "MiB, found 257.0 MiB"));
  remove(big);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_field_formats), cmocka_unit_test(test_continuations),
      cmocka_unit_test(test_reals),         cmocka_unit_test(test_control_and_groups),
      cmocka_unit_test(test_include),       cmocka_unit_test(test_include_control),
      cmocka_unit_test(test_errors),        cmocka_unit_test(test_long_lines),
      cmocka_unit_test(test_case_control),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
