/* Shared helper of the command tests: run a command line through the shell. Include after
 * cmocka.h. */
#ifndef FLEXRIDE_TESTS_CLI_TEST_H
#define FLEXRIDE_TESTS_CLI_TEST_H

#include <stdio.h>
#include <sys/wait.h>

/* Run a command line; stdout and stderr into buf; returns the exit code. */
static inline int fr_sh(const char *cmd, char *buf, size_t size) {
  char line[8192];
  snprintf(line, sizeof line, "%s 2>&1", cmd);
  FILE *p = popen(line, "r");
  assert_non_null(p);
  size_t n = fread(buf, 1, size - 1, p);
  buf[n] = 0;
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

#endif
