/* cli.h - shared pieces of the facetdb command (private to cli/).
 *
 * Each command lives in its own cli/cmd_<name>.c and exports
 *     int cmd_<name>(int argc, char **argv);   argv[0] is the command name
 *     extern const char cmd_<name>_usage[];    full help text
 * The table in main.c lists them.  Commands return the process exit code:
 * 0 ok, 1 failure, 2 usage error.  Messages to stderr read
 * "facetdb: cannot open 'x.off': ..." (lower case, no full stop).
 */
#ifndef FACETDB_CLI_H
#define FACETDB_CLI_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define CLI_OK 0
#define CLI_FAIL 1
#define CLI_USAGE 2

#define CLI_COMMANDS(X)                                                                            \
    X(check, "report the facts and defects of a mesh")                                             \
    X(convert, "convert a mesh between OFF, PLY, OBJ and STL")                                     \
    X(polygonize, "merge quasi-coplanar triangles into polygons (Saha & Biswas)")                  \
    X(sweep, "one Table I row per threshold for a mesh")                                           \
    X(synth, "generate a labelled sample collection of parametric shapes")                         \
    X(index, "add a collection of models to a shape database")                                     \
    X(query, "find the stored models most similar to a mesh")                                      \
    X(signature, "export the polygon-size signature of a model")                                   \
    X(list, "list the models in a shape database")                                                 \
    X(info, "summarise a shape database")                                                          \
    X(remove, "remove models from a shape database")                                               \
    X(eval, "leave-one-out retrieval scores of a labelled database")                               \
    X(render, "draw a polygonized model to PNG or SVG")

#define CLI_DECLARE(name, summary)                                                                 \
    int cmd_##name(int argc, char **argv);                                                         \
    extern const char cmd_##name##_usage[];
CLI_COMMANDS(CLI_DECLARE)
#undef CLI_DECLARE

/* eps as a label: the paper's three decimals, and as many more as it takes
 * to read back the same double (1 and 0.9999 both printed 1.000, 0.9855
 * 0.986); the shortest %g for tiny values.  buf holds cap bytes (40 do). */
void cli_eps_text(char *buf, size_t cap, double eps);

/* s for a human table: itself when it holds no control character, double
 * quote or backslash, else quoted as git quotes paths ("a\nb", octal for
 * other bytes below 0x20 and 0x7f) into buf (cap bytes; cut short if it
 * does not fit), so a name with a newline cannot break a row.  NULL gives
 * "-".  Returns s or buf. */
const char *cli_quoted(char *buf, size_t cap, const char *s);

/* "facetdb: <message>\n" on stderr; returns CLI_FAIL. */
int cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* "facetdb: <fct_last_error()>\n" on stderr; returns CLI_FAIL. */
int cli_error_last(void);

/* "facetdb <cmd>: <message>\n" and the command's usage on stderr; returns
 * CLI_USAGE.  fmt NULL: the usage only. */
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The usage error for what getopt_long returned as c ('?' or ':', with
 * opterr 0 and a ':' leading the short options): "unknown option '--x'",
 * "option '-k' needs a value" or "option '--json' takes no value", then the
 * usage.  One wording for every command.  Returns CLI_USAGE. */
int cli_option_error(const char *cmd, int c, char **argv);

/* Print the usage text of `cmd` to `fp`; returns 0, or CLI_USAGE if unknown. */
int cli_print_usage(FILE *fp, const char *cmd);

/* Parse "0.985,0.945" into out[0..cap); returns the count, or -1 when the
 * text is not a list of finite numbers or holds more than cap.  A value too
 * small for a double reads as the nearest one (1e-400 as 0); too large is
 * refused. */
int cli_parse_doubles(const char *s, double *out, int cap);

/* Which threshold option cli_parse_eps reads: each command's range and
 * wording of a refusal (cli_args.c). */
typedef enum cli_eps_use {
    CLI_EPS_POLYGONIZE,  /* polygonize -e: one value in [-1, 1] */
    CLI_EPS_RENDER,      /* render -e: one value in [-1, 1] */
    CLI_EPS_RENDER_LIST, /* render --eps-list: values in [-1, 1] */
    CLI_EPS_SWEEP,       /* sweep --eps: values in [-1, 1] */
    CLI_EPS_SIGNATURE,   /* signature --eps: values in [-1, 1] */
    CLI_EPS_INDEX        /* index --eps: values in (0, 1], each once */
} cli_eps_use;

/* Parse the thresholds `text` ("0.985,0.945"; one value for the -e
 * options, cap 1) into out[0 .. *n), at most cap of them, as `use`
 * accepts them.  Returns CLI_OK, or CLI_USAGE after printing the
 * command's usage error. */
int cli_parse_eps(double *out, int *n, int cap, const char *text, cli_eps_use use);

/* Parse a whole decimal number in [lo, hi]; returns 0 on success, -1 otherwise. */
int cli_parse_long(const char *s, long lo, long hi, long *out);

/* JSON helpers: a quoted, escaped string (NULL -> null) and a number (NaN
 * and infinities -> null, shortest round-trip form otherwise). */
/* The absolute path under which index stored the file `arg` (malloc'ed;
 * never NULL unless out of memory).  index stores realpath(); a file
 * already deleted has none (and removing or querying a deleted model is
 * common), so then its folder is resolved and its name appended; failing
 * that, a copy of arg. */
char *cli_stored_path(const char *arg);

/* The last component of `path` (a pointer into it). */
const char *cli_file_name(const char *path);

/* The last component of `path` without its extension, into buf (cap
 * bytes); returns buf.  A name that is all extension (".off") is kept. */
const char *cli_base_name(char *buf, size_t cap, const char *path);

void cli_json_string(FILE *fp, const char *s);
void cli_json_number(FILE *fp, double v);

/* One CSV field (RFC 4180): quoted, with doubled quotes, only when it holds
 * a comma, a quote or a line break (paths may hold all three). */
void cli_csv_field(FILE *fp, const char *s);

/* Progress on stderr only when it is a terminal: "label  done/total [####  ]".
 * Call with done == total to finish the line. */
void cli_progress(const char *label, size_t done, size_t total);

/* Open the database at `path` for a command (fct_db_open); on failure
 * print the error.  Returns CLI_OK or CLI_FAIL. */
struct fct_db;
int cli_open_db(struct fct_db **db, const char *path, unsigned flags);

/* The stored model with `id` (a list of zero or one), to release with
 * fct_db_models_free; NULL after printing the error. */
struct fct_db_models;
struct fct_db_models *cli_model_get(struct fct_db *db, int64_t id);

/* Number of online CPUs (>= 1). */
int cli_cpu_count(void);

#endif
