/* Names that input gives to files: a case, a factor, a measurement point, an input file's
 * stem. One rule for all (fr_name_ok) and one way to build a path from such a name
 * (fr_path_join_name), so no input can name a file outside the folder it is written in. */
#include <stdio.h>
#include <string.h>

#include "flexride/output.h"

int fr_name_ok(const char *name) {
  size_t n = name ? strlen(name) : 0;
  if (n == 0 || n > FR_NAME_MAX || name[0] == '.' || name[0] == '-') return 0;
  for (size_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)name[i];
    int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '.' || c == '+' || c == '-';
    if (!ok) return 0;
  }
  return 1;
}

frStatus fr_path_join_name(char *buf, size_t size, const char *dir, const char *prefix,
                           const char *name, const char *suffix, frError *err) {
  if (!fr_name_ok(name))
    return fr_error_set(err, FR_ERR_INPUT, "%s: expected %s, found '%s'", dir, FR_NAME_RULE,
                        name ? name : "");
  size_t dl = strlen(dir);
  int sep = dl > 0 && dir[dl - 1] != '/';
  int n = snprintf(buf, size, "%s%s%s%s%s", dir, sep ? "/" : "", prefix, name, suffix);
  if (n < 0 || (size_t)n >= size)
    return fr_error_set(err, FR_ERR_IO, "%s/%s%s%s: path too long", dir, prefix, name, suffix);
  return FR_OK;
}
