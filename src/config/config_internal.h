/* Internal layout of a loaded input document (src/config_doc.c, src/config_read.c): the
 * libfyaml tree, the node table of cursors handed out by the accessors (which keys were asked
 * on which mapping), the origins of --set values and the resolved-values tree. */
#ifndef FLEXRIDE_CONFIG_INTERNAL_H
#define FLEXRIDE_CONFIG_INTERNAL_H

#include <jansson.h>
#include <libfyaml.h>

#include "flexride/config.h"

/* One cursor target: a node that an accessor has visited, or an absent optional mapping. */
typedef struct frCfgEntry {
  struct fy_node *node;    /* the node, NULL for an absent optional mapping or sequence */
  struct fy_node *keynode; /* its key in the parent mapping, NULL if none */
  int parent;              /* index of the parent entry, -1 for the root */
  char *path;              /* dotted path, "" for the root */
  char *seg;               /* last path segment (a key), NULL for a sequence item */
  size_t item;             /* item index in the parent sequence when seg is NULL */
  int is_array;            /* 1: resolved value is a JSON array, 0: an object */
  char **asked;            /* keys asked for on this mapping (nasked) */
  size_t nasked, capasked; /* count and capacity of asked */
} frCfgEntry;

/* A node that came from an --set assignment: marks inside it refer to that string. */
typedef struct frSetOrigin {
  struct fy_node *node; /* value root, created key or created mapping */
  int col;              /* 1-based column in the assignment of the node's text */
  int is_value;         /* 1: parsed value (inner marks are relative to col - 1) */
} frSetOrigin;

struct frDoc {
  char *path;                /* file name as given */
  char *dir;                 /* folder relative paths resolve against ("." if none) */
  char *text;                /* the input text (the parser refers to it) */
  size_t len;                /* its length [bytes] */
  struct fy_diag *diag;      /* collects parser errors */
  struct fy_parser *parser;  /* parser that built fyd */
  struct fy_document *fyd;   /* the tree, NULL for an empty file until --set adds to it */
  int own_fyd;               /* 1: fyd was made by fy_document_create, not the parser */
  frCfgEntry *ent;           /* node table (nent, capent) */
  size_t nent, capent;       /* count and capacity of ent */
  frSetOrigin *origin;       /* --set origins (norigin, caporigin) */
  size_t norigin, caporigin; /* count and capacity of origin */
  json_t *resolved;          /* resolved values, an object keyed by dotted path */
  char *set_prefix;          /* key prefix of the --set assignments (fr_doc_set_at), or NULL */
};

/* Node table. fr_doc_entry returns the index of the entry for node (created if new; node NULL
 * makes an entry for an absent key, a JSON array if is_array), or -1 when out of memory. */
int fr_doc_entry(frDoc *doc, struct fy_node *node, int parent, const char *seg, size_t item,
                 struct fy_node *keynode, int is_array);
/* Record key as asked on entry idx; returns 0, or -1 when out of memory. */
int fr_doc_ask(frDoc *doc, int idx, const char *key);
/* Dotted path of key in entry idx (key NULL: the entry's own path) into buf. */
void fr_doc_key_path(const frDoc *doc, int idx, const char *key, char *buf, size_t size);

/* "file:line:col" of a node (NULL: of the nearest node of entry idx) into buf. */
void fr_doc_mark(const frDoc *doc, struct fy_node *node, int idx, char *buf, size_t size);
/* An input error "mark: dotted: message"; returns FR_ERR_INPUT. */
frStatus fr_doc_errorf(const frDoc *doc, struct fy_node *at, int idx, const char *dotted,
                       frError *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* Add n to the --set origins; returns 0, or -1 when out of memory. */
int fr_doc_add_origin(frDoc *doc, struct fy_node *n, int col, int is_value);

/* Resolved values: store value (stolen) under key of entry idx, or at item i of a sequence
 * entry (key NULL). */
void fr_doc_record(frDoc *doc, int idx, const char *key, json_t *value);
void fr_doc_record_item(frDoc *doc, int idx, size_t i, json_t *value);

/* Scalar text of a node copied into buf ('\0'-terminated, truncated); returns its length. */
size_t fr_node_text(struct fy_node *n, char *buf, size_t size);
/* 1 if n came from an --set assignment. */
int fr_doc_node_is_set(const frDoc *doc, struct fy_node *n);
/* Parser configuration of the document (its diag collects errors). */
struct fy_parse_cfg fr_doc_parse_cfg(const frDoc *doc);
/* The collected parser error after skip earlier ones, or NULL. */
struct fy_diag_error *fr_doc_diag_error(const frDoc *doc, int skip);
/* Number of parser errors collected so far. */
int fr_doc_error_count(const frDoc *doc);
/* Structural checks of a subtree: no aliases or tags, plain unique keys. */
frStatus fr_doc_check_tree(const frDoc *doc, struct fy_node *n, const char *path, frError *err);
/* 1 if text is .inf, -.inf, .nan and the like. */
int fr_text_is_special_float(const char *text);
/* 1 if text is a YAML number (decimal, optional fraction and exponent). */
int fr_text_is_number(const char *text);
/* 1 if n is a plain (unquoted, untagged) scalar. */
int fr_node_is_plain(struct fy_node *n);
/* 1 if n is a null scalar (empty, ~ or null, unquoted). */
int fr_node_is_null(struct fy_node *n);
/* A short description of what a node holds, for "found …" (e.g. -0.001, 'heavy', a mapping). */
void fr_node_describe(struct fy_node *n, char *buf, size_t size);
/* Damerau-Levenshtein (optimal string alignment) distance of a and b. */
size_t fr_edit_distance(const char *a, const char *b);
/* The closest of names[0..n) to word if close enough to be a likely typo, else NULL. */
const char *fr_suggest(const char *word, const char *const *names, size_t n);

#endif
