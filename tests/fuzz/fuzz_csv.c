/* Fuzz target of the CSV time-history reader: reads the bytes as a CSV file. A failure must be
 * an input error naming the file and a line:col mark; a success must hold only finite values,
 * find every column by its name, and write back and read again bit for bit. The reader's
 * number parser is also checked against strtod at every cell start of the bytes: where it
 * takes a text, the same double bit for bit and the same end. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/output.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The bytes into a temporary file; its path into path (empty on failure). */
static void write_input(const uint8_t *data, size_t size, char *path, size_t psize) {
  const char *dir = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
  snprintf(path, psize, "%s/fuzz_csv.XXXXXX", dir);
  int fd = mkstemp(path);
  if (fd < 0) {
    path[0] = '\0';
    return;
  }
  FILE *fp = fdopen(fd, "wb");
  if (!fp || fwrite(data, 1, size, fp) != size) {
    if (fp) fclose(fp);
    unlink(path);
    path[0] = '\0';
    return;
  }
  fclose(fp);
}

/* An error must be an input error "<path>:<line>:<col>: ..." (or out of memory). */
static void check_error(frStatus s, const frError *err, const char *path) {
  size_t pl = strlen(path);
  unsigned line = 0, col = 0;
  if (s == FR_ERR_NOMEM) return;
  if (s != FR_ERR_INPUT || strncmp(err->msg, path, pl) ||
      sscanf(err->msg + pl, ":%u:%u:", &line, &col) != 2 || line == 0 || col == 0) {
    fprintf(stderr, "bad error (%s): %s\n", fr_status_str(s), err->msg);
    abort();
  }
}

/* A table read back must be finite, searchable, and survive a write/read round trip. */
static void check_table(const frTable *t, const char *path) {
  for (size_t i = 0; i < t->nrow * t->ncol; i++)
    if (!isfinite(t->data[i])) abort();
  for (size_t c = 0; c < t->ncol; c++) {
    int k = fr_table_column(t, t->names[c]);
    if (k < 0 || k > (int)c) abort();
  }
  char out[4200];
  snprintf(out, sizeof out, "%s.rt.csv", path);
  frError err;
  frTable back;
  if (fr_csv_write(out, (const char *const *)t->names, t->ncol, t->data, t->nrow, &err) != FR_OK)
    return; /* e.g. a name with a comma cannot be written back as one cell */
  frStatus s = fr_csv_load(out, &back, &err);
  unlink(out);
  if (s != FR_OK) return; /* names that look like numbers or carry separators */
  if (back.nrow != t->nrow || back.ncol != t->ncol ||
      memcmp(back.data, t->data, t->nrow * t->ncol * sizeof(double)))
    abort();
  fr_table_free(&back);
}

/* fr_parse_number against strtod at every start of a cell (the first byte, and after each
 * ',' or line end) of the bytes as a '\0'-terminated text. */
static void check_numbers(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) return;
  memcpy(text, data, size);
  text[size] = '\0';
  for (size_t i = 0; i < size; i++) {
    if (i > 0 && text[i - 1] != ',' && text[i - 1] != '\n' && text[i - 1] != '\0') continue;
    const char *end;
    char *send;
    double a, b;
    if (!fr_parse_number(text + i, &end, &a)) continue;
    b = strtod(text + i, &send);
    if (memcmp(&a, &b, sizeof a) != 0 || end != send) {
      fprintf(stderr, "fr_parse_number '%.40s': %.17g, strtod %.17g\n", text + i, a, b);
      abort();
    }
  }
  free(text);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  check_numbers(data, size);
  char path[4096];
  write_input(data, size, path, sizeof path);
  if (!path[0]) return 0;
  frTable t;
  frError err;
  fr_error_clear(&err);
  frStatus s = fr_csv_load(path, &t, &err);
  if (s == FR_OK) {
    check_table(&t, path);
    fr_table_free(&t);
  } else {
    check_error(s, &err, path);
  }
  unlink(path);
  return 0;
}
