/* Output files: atomic writes (temporary name, then rename), channels.csv, summary.json,
 * CSV time-history reading for post-processing, and PNG plots through gnuplot. */
#ifndef FLEXRIDE_OUTPUT_H
#define FLEXRIDE_OUTPUT_H

#include <stdio.h>

#include "flexride/flexride.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A file written under a temporary name in the same folder and renamed on commit, so an
 * interrupted run never leaves a half file that looks whole. */
typedef struct frOutFile {
  FILE *fp;            /* open stream to write to */
  char path[4096];     /* final path */
  char tmp_path[4096]; /* temporary path */
} frOutFile;

frStatus fr_outfile_open(frOutFile *f, const char *path, frError *err);
/* Flush, close, check for write errors, rename to the final path. */
frStatus fr_outfile_commit(frOutFile *f, frError *err);
/* Close and remove the temporary file. Safe on a file that was never opened. */
void fr_outfile_abort(frOutFile *f);
/* mkdir -p. */
frStatus fr_mkdir_p(const char *dir, frError *err);
/* dir + "/" + name into buf; FR_ERR_IO if it does not fit. */
frStatus fr_path_join(char *buf, size_t size, const char *dir, const char *name, frError *err);

/* Names that input gives to files (a study's cases and factors, a body's measurement points,
 * an input file's stem for the default output folder): 1 to FR_NAME_MAX characters of
 * [A-Za-z0-9_.+-], the first neither '.' nor '-', so never "." or "..", a path, an absolute
 * name, a hidden file or an option. */
#define FR_NAME_MAX 63
#define FR_NAME_RULE "a name of 1 to 63 letters, digits and _ . + - (the first neither '.' nor '-')"
/* 1 if name may become a file or folder name (the rule above). */
int fr_name_ok(const char *name);
/* dir + "/" + prefix + name + suffix into buf, where name came from input and prefix and
 * suffix are the program's own: the one way a path is built from an input's name.
 * FR_ERR_INPUT ("DIR: expected " FR_NAME_RULE ", found 'NAME'") unless fr_name_ok(name);
 * FR_ERR_IO if it does not fit. */
frStatus fr_path_join_name(char *buf, size_t size, const char *dir, const char *prefix,
                           const char *name, const char *suffix, frError *err);

/* The set of output files of one command, all or nothing: fr_out_stage_begin creates the
 * output folder (with its parents) and a staging folder inside it before any work, so a
 * folder that cannot be created or written is found first (FR_ERR_INPUT, exit 2); the command
 * writes into .stage; fr_out_stage_publish then removes the command's own files (owned, a
 * NULL-terminated list of names) that this run did not write, so no stale output stays, and
 * renames the staged files into the folder; if a rename fails, the files already renamed and
 * the staged ones are removed. fr_out_stage_abort removes the staging folder and the folders
 * begin created, so bad input leaves nothing. Other files in the folder are never touched. */
typedef struct frOutStage {
  char dir[4096];   /* final output folder */
  char stage[4200]; /* staging folder inside it, where the command writes */
  char made[4096];  /* topmost folder that begin created ("" if it existed) */
} frOutStage;

frStatus fr_out_stage_begin(frOutStage *s, const char *dir, frError *err);
/* A path as it is named once published, for messages: with its staging folder component
 * ("DIR/.flexride.tmp.XXXXXX/name" -> "DIR/name") dropped into buf, which is returned; path
 * itself when it has none (or buf is too small). */
const char *fr_out_final_path(const char *path, char *buf, size_t size);
frStatus fr_out_stage_publish(frOutStage *s, const char *const *owned, frError *err);
void fr_out_stage_abort(frOutStage *s);

/* A table of named columns (row-major data), as written to or read from CSV. Column names
 * carry their unit: "time[s]", "driver_az[m/s^2]". */
typedef struct frTable {
  size_t nrow, ncol;  /* rows, columns */
  char **names;       /* column names (ncol) */
  double *data;       /* values, row-major (nrow x ncol) */
  size_t *line;       /* 1-based file line of each row, for messages (nrow; NULL if not read) */
  size_t header_line; /* 1-based file line of the header (0 if not read) */
  size_t *name_col;   /* 1-based column of each name in the header line (ncol; NULL if not read) */
} frTable;

/* v as printf("%.17g") writes it (the same bytes, several times faster) into out (at least
 * FR_FMT_G17_MAX bytes, '\0'-terminated); returns the length. */
#define FR_FMT_G17_MAX 32
size_t fr_fmt_g17(double v, char *out);
/* A plain decimal at s ([+-] digits [. digits] [e [+-] digits], at most 19 significant
 * digits) as strtod reads it, the same double bit for bit: 1 with *out and *end (the first
 * character after it), or 0 where it is anything else or this cannot tell (strtod then). */
int fr_parse_number(const char *s, const char **end, double *out);

/* Write a CSV (header row, then rows; %.17g so values round-trip bit for bit). */
frStatus fr_csv_write(const char *path, const char *const *names, size_t ncol, const double *data,
                      size_t nrow, frError *err);
/* The same with only the columns c where keep[c] is nonzero (keep NULL: all). */
frStatus fr_csv_write_cols(const char *path, const char *const *names, size_t ncol,
                           const double *data, size_t nrow, const unsigned char *keep,
                           frError *err);
/* A CSV written in pieces: the header at open, then rows as they come (the same bytes as
 * fr_csv_write_cols of all of them), the file in place at close (written atomically).
 * keep (NULL: all columns) must outlive the stream. */
typedef struct frCsvStream frCsvStream;
frStatus fr_csv_stream_open(const char *path, const char *const *names, size_t ncol,
                            const unsigned char *keep, frCsvStream **out, frError *err);
/* nrow rows of ncol values, row-major. */
void fr_csv_stream_rows(frCsvStream *s, const double *data, size_t nrow);
/* commit 1: flush and put the file in place (an I/O error is reported); 0: discard it. */
frStatus fr_csv_stream_close(frCsvStream *s, int commit, frError *err);
/* Largest CSV file read [bytes] (channel histories for metrics, measured road profiles). */
#define FR_CSV_MAX_BYTES ((size_t)256 << 20)
#define FR_CSV_MAX_COLS 65536 /* columns of a CSV file */
/* Read a CSV with a header row; every other cell must be a finite number. Errors name the
 * file, line and column; a column name given twice (the same name before its "[unit]") is an
 * error; a file over FR_CSV_MAX_BYTES is refused (FR_ERR_INPUT). */
frStatus fr_csv_load(const char *path, frTable *t, frError *err);
void fr_table_free(frTable *t);
/* Index of a column by name (exact, or the name before its "[unit]"); -1 if absent. */
int fr_table_column(const frTable *t, const char *name);
/* The unit of column c: the text inside "[...]" of its name, "" if it has none. */
void fr_table_unit(const frTable *t, size_t c, char *buf, size_t size);

/* Write a jansson json_t * (as void *) with sorted keys and 2-space indent, atomically. */
frStatus fr_json_write(const char *path, void *json, frError *err);

/* One curve of a plot: columns xcol, ycol (0-based) of a CSV file. */
typedef struct frPlotSeries {
  const char *csv;   /* CSV file with a header row */
  int xcol, ycol;    /* 0-based columns */
  const char *label; /* legend text */
  int dash;          /* gnuplot dash type (1 solid, 2 dashed, 3 dotted...); 0: by order */
  int colour;        /* gnuplot line type's colour (1..8); 0: by order */
} frPlotSeries;

#define FR_PLOT_MAX_SERIES 96
/* A PNG plot; with npanels > 1 the series are spread over stacked panels by .panel, each
 * with its legend right of the plot (x axes aligned) and about four y tick labels. The k-th
 * curve of a panel is drawn, unless its series says otherwise, with dash type k mod 5 + 1
 * (solid, dashed, dotted, dash-dot, dash-dot-dot) over the earlier ones, so a curve lying on
 * another stays visible. */
typedef struct frPlot {
  const char *png;             /* output PNG path */
  const char *title;           /* plot title */
  const char *xlabel, *ylabel; /* axis labels with units */
  int logx, logy;              /* logarithmic axes */
  int width_px, height_px;     /* 0: 1200 x 800 */
  size_t nseries;              /* number of curves */
  frPlotSeries series[FR_PLOT_MAX_SERIES];
  int panel[FR_PLOT_MAX_SERIES];                /* panel index per series (0-based) */
  int npanels;                                  /* 0 or 1: one panel */
  const char *panel_ylabel[FR_PLOT_MAX_SERIES]; /* y label per panel (NULL: ylabel) */
  int every; /* plot every n-th data row (0 or 1: all), for long records */
  const char *panel_xlabel[FR_PLOT_MAX_SERIES]; /* x label per panel (NULL: xlabel) */
  double xmin, xmax; /* x range of every panel where xmin < xmax (else autoscaled) */
  int bars;          /* 1: each row a vertical bar from 0 (a bar chart), not a curve */
  int ydecades;      /* logy: each panel's y axis spans at most this many decades below its
                        largest value (0: autoscaled), so numerical noise does not squash it */
  int points;        /* 1: each row a point joined by a thin line (values, not bars) */
  const char *const *xtic_label; /* x tick labels, label i at x = i + 1 (NULL: numbers) */
  size_t nxtic;
} frPlot;

/* A CSV to plot n samples of ny series from: column 0 is x[i * xstride], column 1 + j is
 * y[j][i * ystride]. With n > 2 nbin, each of nbin runs of samples gives two rows, the least
 * and the greatest value of each series in their time order (at the run's first and last x),
 * so a curve drawn from it at up to nbin pixel columns looks as drawn from every sample. */
#define FR_PLOT_ENVELOPE_BINS 4000 /* runs of samples: more than a plot's pixel columns */
frStatus fr_plot_envelope_write(const char *path, const double *x, size_t xstride,
                                const double *const *y, size_t ystride, size_t ny, size_t n,
                                size_t nbin, frError *err);

/* Render with gnuplot (written to a temporary PNG, then renamed). FR_ERR_IO if gnuplot is
 * missing or fails: callers treat that as a warning, not a failed run. */
frStatus fr_plot_png(const frPlot *p, frError *err);

/* A plot rendered by a thread of its own (gnuplot runs as a process: two plots take two
 * cores): start, then join for its outcome (its message in .e). Where no thread can be
 * made it is rendered at the join. The plot must outlive the task. */
typedef struct frPlotTask {
  const frPlot *plot;
  void *th; /* its thread (a pthread_t), or NULL */
  int threaded;
  frStatus st;
  frError e;
} frPlotTask;
void fr_plot_task_start(frPlotTask *t, const frPlot *p);
frStatus fr_plot_task_join(frPlotTask *t);

#ifdef __cplusplus
}
#endif
#endif
