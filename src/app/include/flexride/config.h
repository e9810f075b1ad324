/* Typed reading of YAML input files (libfyaml) with precise error marks.
 *
 * The accessors are the schema: each fr_cfg_* call names a key of a mapping, checks its type
 * and range, and records the key as known for that mapping. After a file has been read,
 * fr_doc_check_unknown() reports any key that no accessor asked for, with a "did you mean"
 * suggestion among the keys that were asked for. Every error reads
 *     file:line:col: dotted.key: expected …, found …
 * Values given with --set are applied to the document before reading and carry the mark
 * "--set:1:col". Every value read (defaults included) is recorded in a resolved tree that
 * summary.json reports.
 *
 * Loader names, in flexride and flexbody alike: `_load` opens a file by its path
 * (fr_doc_load, fr_scenario_load, fr_vehicle_model_load, fr_csv_load, fb_bdf_load,
 * fb_modal_file_load); `_read` reads what is already in memory, a document, a mapping or a
 * text (fr_doc_read_string, fr_beam_read, fb_bdf_read_string, fr_tire_read, fr_spring_read,
 * fr_road_features_read, the ops tables' read). */
#ifndef FLEXRIDE_CONFIG_H
#define FLEXRIDE_CONFIG_H

#include <stddef.h>

#include "flexride/flexride.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frDoc frDoc; /* one loaded input file */

/* A cursor on a node of a document: a mapping, a sequence or a scalar. Cheap to copy. */
typedef struct frCfg {
  frDoc *doc; /* owning document */
  void *node; /* struct fy_node * */
  int index;  /* internal: index into the document's node table, -1 if none */
} frCfg;

typedef enum frNeed { FR_OPTIONAL = 0, FR_REQUIRED = 1 } frNeed;

/* A closed/open interval for range checks; use the FR_BOUND_* helpers. */
typedef struct frBound {
  double lo, hi;        /* limits */
  int lo_open, hi_open; /* 1: strict inequality at that end */
} frBound;
#define FR_BOUND_ANY ((frBound){-1e308, 1e308, 0, 0})
#define FR_BOUND_POS ((frBound){0.0, 1e308, 1, 0})    /* > 0 */
#define FR_BOUND_NONNEG ((frBound){0.0, 1e308, 0, 0}) /* >= 0 */
#define FR_BOUND_RANGE(a, b) ((frBound){(a), (b), 0, 0})

/* Load and parse a YAML file. Parser errors carry file:line:col. */
frStatus fr_doc_load(const char *path, frDoc **out, frError *err);
/* Parse YAML text held in memory; name is used in messages in place of a file name, and
 * relative paths resolve against dir (NULL: the current folder). */
frStatus fr_doc_read_string(const char *name, const char *dir, const char *text, size_t len,
                            frDoc **out, frError *err);
void fr_doc_free(frDoc *doc);

/* Apply one override "dotted.key=VALUE" (VALUE is a YAML scalar or flow collection, such as
 * 0.00025, true, [1, 2, 3]). Sequence items are addressed by index: "roads.bars.0.height". A
 * key that does not exist is added, so the unknown-key check reports it if nothing reads it. */
frStatus fr_doc_set(frDoc *doc, const char *assignment, frError *err);
/* fr_doc_set for a document read as a part of another: the assignment as typed, whose first
 * skip characters are the key prefix naming this document there, ending in '.' ("vehicle."
 * for the vehicle file of a scenario, "vehicle.front." for its front corner file). The path
 * starts after the prefix; marks count columns in the whole text and messages name the whole
 * key ("--set:1:27: vehicle.front.spring.rate: ..."). One prefix per document. */
frStatus fr_doc_set_at(frDoc *doc, const char *assignment, size_t skip, frError *err);

frCfg fr_doc_root(frDoc *doc);
const char *fr_doc_path(const frDoc *doc); /* the file name as given */
const char *fr_doc_dir(const frDoc *doc);  /* the folder relative paths resolve against */

/* 1 if the mapping m has key (and records the key as known). */
int fr_cfg_has(frCfg m, const char *key);

/* Sub-mapping / sequence of a mapping. A missing optional key gives a cursor with node NULL
 * (fr_cfg_is_null), or n = 0 for a sequence; so does a key with an empty value ("key:" with
 * everything under it commented out), so that its keys take their defaults. */
frStatus fr_cfg_map(frCfg m, const char *key, frNeed need, frCfg *out, frError *err);
frStatus fr_cfg_seq(frCfg m, const char *key, frNeed need, frCfg *out, size_t *n, frError *err);
frCfg fr_cfg_item(frCfg seq, size_t i); /* item i of a sequence */
int fr_cfg_is_null(frCfg c);

/* Scalars of a mapping. With FR_OPTIONAL and the key absent, *out is left as it was (set the
 * default before the call) and recorded as resolved. */
frStatus fr_cfg_real(frCfg m, const char *key, frNeed need, frBound b, double *out, frError *err);
frStatus fr_cfg_int(frCfg m, const char *key, frNeed need, long lo, long hi, long *out,
                    frError *err);
frStatus fr_cfg_bool(frCfg m, const char *key, frNeed need, int *out, frError *err);
/* A string; copied into buf (size bytes). */
frStatus fr_cfg_string(frCfg m, const char *key, frNeed need, char *buf, size_t size, frError *err);
/* One of a NULL-terminated list of names; *out is its index. */
frStatus fr_cfg_choice(frCfg m, const char *key, frNeed need, const char *const *names, int *out,
                       frError *err);
/* A file path, resolved against the document's folder when relative; copied into buf. */
frStatus fr_cfg_path(frCfg m, const char *key, frNeed need, char *buf, size_t size, frError *err);
/* A fixed-length sequence of reals, such as a point [x, y, z]: exactly n items. */
frStatus fr_cfg_reals(frCfg m, const char *key, frNeed need, size_t n, frBound b, double *out,
                      frError *err);
/* A sequence of reals of any length ≤ max: *n gets the count (0 when the key is absent). */
frStatus fr_cfg_real_list(frCfg m, const char *key, frNeed need, size_t max, frBound b, double *out,
                          size_t *n, frError *err);
/* A table of rows of ncol reals each, e.g. a force–velocity curve [[v, F], …]: at most
 * max_rows rows into out (row-major); *nrows gets the count. */
frStatus fr_cfg_table(frCfg m, const char *key, frNeed need, size_t ncol, size_t max_rows,
                      double *out, size_t *nrows, frError *err);

/* Scalars of a sequence item (the item itself is the value). */
frStatus fr_cfg_item_real(frCfg seq, size_t i, frBound b, double *out, frError *err);
/* A string item of a sequence; copied into buf (size bytes). */
frStatus fr_cfg_item_string(frCfg seq, size_t i, char *buf, size_t size, frError *err);

/* Like fr_cfg_path, and the file must exist and be a regular file. */
frStatus fr_cfg_file(frCfg m, const char *key, frNeed need, char *buf, size_t size, frError *err);

/* Generic walking (for tools that read arbitrary keys): what a cursor holds, how many pairs
 * or items it has, and the key of pair i of a mapping (copied into buf; NULL if none or if it
 * does not fit). Walking does not mark keys as known; the accessors do. */
typedef enum frCfgKind { FR_CFG_NONE, FR_CFG_SCALAR, FR_CFG_SEQUENCE, FR_CFG_MAPPING } frCfgKind;
frCfgKind fr_cfg_kind(frCfg c);
size_t fr_cfg_size(frCfg c);
const char *fr_cfg_key_at(frCfg m, size_t i, char *buf, size_t size);

/* A document given where another kind is read: where root lacks key (the one every file of
 * the kind `what` has, e.g. "vehicle" of a "scenario") but has the top-level key of another
 * kind (beam file, study file, vehicle file, corner file), an input error at that key naming
 * the command that reads it; FR_OK otherwise (the reader then names what is missing). */
frStatus fr_cfg_expect_kind(frCfg root, const char *key, const char *what, frError *err);

/* Report an error at the mark of key in mapping m (or of the mapping itself if key is NULL):
 * "file:line:col: dotted.key: <message>". Returns FR_ERR_INPUT. */
frStatus fr_cfg_error(frCfg m, const char *key, frError *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* "file:line:col" of key in mapping m (of the mapping itself if key is NULL or absent) into
 * buf, for messages that name a second place. */
void fr_cfg_mark(frCfg m, const char *key, char *buf, size_t size);

/* After reading: any key of a visited mapping that no accessor asked for is an error
 * "file:line:col: dotted.key: unknown key (did you mean 'x'?)". Keys of mappings that were
 * never visited are reported as unknown keys of their parent. */
frStatus fr_doc_check_unknown(frDoc *doc, frError *err);

/* The resolved values read so far, as a JSON object (jansson json_t *, new reference). */
void *fr_doc_resolved_json(const frDoc *doc);

#ifdef __cplusplus
}
#endif
#endif
