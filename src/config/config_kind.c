/* Which kind of input file a document is, from its top-level keys, so that a file given to
 * the wrong command is refused with the command that reads it ("this looks like a beam
 * file: use flexride beam FILE"), not with the first key it lacks. */
#include <stdio.h>

#include "config_internal.h"

/* Each kind: the key only it has at the top level, what it is, the command that reads it. */
static const struct {
  const char *key, *what, *command;
} fr_kinds[] = {
    {"vehicle", "scenario", "flexride run"},      {"beam", "beam file", "flexride beam"},
    {"factors", "study file", "flexride sweep"},  {"cases", "study file", "flexride sweep"},
    {"wheelbase", "vehicle file", "flexride kc"}, {"hardpoints", "corner file", NULL},
};

frStatus fr_cfg_expect_kind(frCfg root, const char *key, const char *what, frError *err) {
  if (fr_cfg_kind(root) != FR_CFG_MAPPING || fr_cfg_has(root, key)) return FR_OK;
  for (size_t i = 0; i < sizeof fr_kinds / sizeof fr_kinds[0]; i++) {
    if (!fr_cfg_has(root, fr_kinds[i].key)) continue;
    char at[1100], use[1200];
    fr_cfg_mark(root, fr_kinds[i].key, at, sizeof at);
    const char *path = root.doc ? root.doc->path : "<input>";
    if (fr_kinds[i].command)
      snprintf(use, sizeof use, "use %s %s", fr_kinds[i].command, path);
    else
      snprintf(use, sizeof use, "a vehicle file names it (front.corner, rear.corner)");
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: %s: this looks like a %s (key '%s'), not a %s (no key '%s' at the "
                        "top level): %s",
                        at, fr_kinds[i].key, fr_kinds[i].what, fr_kinds[i].key, what, key, use);
  }
  return FR_OK;
}
