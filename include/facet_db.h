/*
 * facet_db.h - the one public header of facetdb's database module: a SQLite
 * store of models, their polygonizations, polygons and descriptor vectors,
 * and a FLANN nearest-neighbour index over the vectors of one kind, saved
 * next to the database and tied to its state.
 *
 * It reads descriptor/'s public header (and through it engine/'s).  SQLite
 * and FLANN failures are translated here into a fct_status and a per-thread
 * message (fct_last_error()); no raw SQLite or FLANN code leaves the module.
 *
 * Threads: one fct_db handle belongs to one thread at a time.  Several
 * processes (and several handles) may use one database file at once: SQLite
 * runs in WAL mode, readers never block the writer, and a writer waits for
 * another writer up to the busy timeout (10 s) and then fails with
 * FCT_ERR_BUSY.  See docs/database.md for the schema and the file formats.
 */
#ifndef FACET_DB_H
#define FACET_DB_H

#include "facet_descriptor.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Schema version written to PRAGMA user_version.  A database with a larger
 * version is refused (FCT_ERR_VERSION); a smaller one is migrated on open
 * (unless read-only). */
#define FCT_DB_SCHEMA_VERSION 1

/* ------------------------------------------------------------------------ */
/* Opening                                                                   */
/* ------------------------------------------------------------------------ */

typedef struct fct_db fct_db;

enum {
    FCT_DB_CREATE = 1,  /* create the file (and the schema) when missing */
    FCT_DB_READONLY = 2 /* never write (queries, list, info) */
};

/*
 * Open (or with FCT_DB_CREATE create) the database at `path`.  Fails with
 * FCT_ERR_NOTFOUND when the file is missing and CREATE is not given,
 * FCT_ERR_DB when it is not a facetdb database (garbage, another
 * application's SQLite file), or is empty (no schema yet) and CREATE is not
 * given (the file is then left as it is), FCT_ERR_VERSION when its schema
 * is newer than this build's, FCT_ERR_BUSY when a lock is held past the
 * busy timeout.  READONLY works where the file or its folder cannot be
 * written (another user's database, a read-only mount): through the
 * writer's shared-memory file while one is at work, else, with no
 * write-ahead log pending, by reading the file as immutable, under an
 * flock() that facetdb's writers wait for (and it for them).  Free with
 * fct_db_free.
 */
int fct_db_open(fct_db **out, const char *path, unsigned flags);

/* Close; accepts NULL.  Rolls back an open transaction. */
void fct_db_free(fct_db *db);

/* The path given to fct_db_open (borrowed). */
const char *fct_db_path(const fct_db *db);

/* Busy timeout in milliseconds (default 10000). */
void fct_db_set_busy_timeout(fct_db *db, int ms);

/* ------------------------------------------------------------------------ */
/* Transactions                                                              */
/* ------------------------------------------------------------------------ */

/* Start a write transaction (BEGIN IMMEDIATE: takes the write lock now,
 * waiting up to the busy timeout).  Writes outside a transaction run in
 * their own. */
int fct_db_begin(fct_db *db);

/* Start a read transaction: every read until fct_db_commit sees one
 * consistent snapshot, whatever other processes commit meanwhile. */
int fct_db_begin_read(fct_db *db);

/* Commit (bumps the generation first when the transaction changed the set of
 * descriptor vectors).  Rollback discards the transaction; both accept a
 * handle with no transaction open (no-op). */
int fct_db_commit(fct_db *db);
int fct_db_rollback(fct_db *db);

/* ------------------------------------------------------------------------ */
/* Settings                                                                  */
/* ------------------------------------------------------------------------ */

/* The descriptor parameters fixed by the first index (FCT_ERR_NOTFOUND when
 * none are stored yet). */
int fct_db_params_get(fct_desc_params *p, fct_db *db);

/*
 * Store `p` (and the kind/version/dimension of every descriptor kind this
 * build computes) when the database has none yet; otherwise compare and
 * fail with FCT_ERR_MISMATCH and a message naming the difference (another
 * eps list, other descriptor parameters, or a descriptor version changed
 * since the vectors were written: the database must be re-indexed).
 * FCT_ERR_INVALID when an eps value is repeated.
 */
int fct_db_params_check_set(fct_db *db, const fct_desc_params *p);

/* Free-form settings (key/value text), e.g. "max_polygons".  get sets
 * *found (0 when the key is absent, buf then ""; found may be NULL); a
 * value of cap bytes or more is FCT_ERR_LIMIT (buf then "", never a cut
 * value).  A NULL key, or a NULL value to set, is FCT_ERR_INVALID. */
int fct_db_setting_get(char *buf, size_t cap, int *found, fct_db *db, const char *key);
int fct_db_setting_set(fct_db *db, const char *key, const char *value);

/* The generation: bumped by every commit that changes the descriptor set. */
int fct_db_generation(int64_t *gen, fct_db *db);

/* ------------------------------------------------------------------------ */
/* Models                                                                    */
/* ------------------------------------------------------------------------ */

typedef struct fct_db_model {
    int64_t id;        /* > 0, assigned by fct_db_put */
    const char *path;  /* absolute path of the file (unique) */
    const char *name;  /* file name without folder and extension */
    const char *label; /* class, or NULL */
    uint64_t hash;     /* fct_hash64 of the file bytes */
    int64_t size;      /* file size in bytes */
    uint32_t n_vertices, n_faces, n_triangles;
    double area, volume; /* input surface area; volume NAN when not closed */
    double bbox_lo[3], bbox_hi[3];
    double added;        /* Unix time it was (re)indexed */
} fct_db_model;

/* One polygonization of a model: the report and its area-sorted polygons. */
typedef struct fct_db_level {
    fct_poly_report report;          /* report.eps is the threshold */
    uint32_t n_polygons;
    const fct_sig_polygon *polygons; /* n_polygons, decreasing area */
} fct_db_level;

typedef struct fct_db_vector {
    fct_desc_kind kind;
    uint32_t version;
    uint32_t dim;
    const float *data; /* dim floats */
} fct_db_vector;

/* Everything stored about one model (all pointers borrowed by fct_db_put). */
typedef struct fct_db_entry {
    fct_db_model model; /* id ignored */
    uint32_t n_levels;
    const fct_db_level *levels;
    uint32_t n_vectors;
    const fct_db_vector *vectors;
} fct_db_entry;

/*
 * Insert a model with its levels and vectors, replacing every row of a model
 * with the same path (which keeps its id).  Runs in the open transaction, or
 * in its own when none is open; a model is always written whole or not at
 * all.  The new id goes to *id (may be NULL).
 */

/* fct_db_put, and *replaced (may be NULL) set to 1 when a model with that
 * path existed when the row was written (its rows were replaced under its
 * id: an update), 0 when the model was added.  What a caller decided from an
 * earlier read may be out of date by then: another process may have added
 * or removed the path meanwhile. */
int fct_db_put(int64_t *id, int *replaced, fct_db *db, const fct_db_entry *e);

/* Give model `id` a new path and name (a moved file).  FCT_ERR_NOTFOUND when
 * there is no such model. */
int fct_db_move(fct_db *db, int64_t id, const char *path, const char *name);

/* Set (label NULL: clear) the class of model `id`. */
int fct_db_set_label(fct_db *db, int64_t id, const char *label);

/* Delete model `id` and all its rows.  FCT_ERR_NOTFOUND when absent. */
int fct_db_remove(fct_db *db, int64_t id);

/* A selection of models; strings belong to the list. */
typedef struct fct_db_models {
    size_t n;
    fct_db_model *items; /* by id */
} fct_db_models;

/* Which models fct_db_models_new returns: all fields that are set must match. */
typedef struct fct_db_filter {
    int64_t id;       /* 0: any */
    const char *path; /* NULL: any */
    int by_hash;      /* non-zero: hash must equal `hash` */
    uint64_t hash;
} fct_db_filter;

/* Models matching `f` (NULL: all), ordered by id.  Free with
 * fct_db_models_free (accepts NULL). */
int fct_db_models_new(fct_db_models **out, fct_db *db, const fct_db_filter *f);
void fct_db_models_free(fct_db_models *m);

/* Call fn for every stored polygon of model `model_id` (0: every model), in
 * the order model id, eps (as listed in the settings), rank.  fn returns 0
 * to go on, anything else to stop (returned). */
typedef int (*fct_db_polygon_fn)(void *ctx, int64_t model_id, double eps,
                                 const fct_sig_polygon *poly);
int fct_db_polygons_foreach(fct_db *db, int64_t model_id, fct_db_polygon_fn fn, void *ctx);

/* Stored reports of model `model_id`: out[0 .. min(cap, n)) in eps order;
 * returns the count or a negative status.  Only the fields the database
 * keeps are set (eps, v_in, f_in, v_out, n_polygons, polygon_space, n_loops,
 * n_holes, area/volume in and out, dA_pct, dV_pct, compression). */
int fct_db_reports_get(fct_poly_report *out, uint32_t cap, fct_db *db, int64_t model_id);

/* Run SQLite's PRAGMA integrity_check (cost: reads the whole file).  0
 * when it reports "ok", else FCT_ERR_DB with its first complaint. */
int fct_db_check(fct_db *db);

/* Summary of the database for `info`. */
typedef struct fct_db_info {
    int schema_version;
    int64_t generation;
    int64_t n_models, n_labelled, n_classes, n_polygons, n_vectors;
    fct_desc_params params;
    int has_params;
    char params_text[512];
    int64_t file_bytes; /* database file (+ WAL) */
} fct_db_info;

/* Fill *out (caller's struct) from one read of the database (in the open
 * read transaction, if any).  Cost: five count(*) queries, two of them over
 * every polygon and vector row (linear in the database), and a stat of
 * the file and its WAL.  Neither argument may be NULL. */
int fct_db_info_get(fct_db_info *out, fct_db *db);

/* ------------------------------------------------------------------------ */
/* Vectors                                                                   */
/* ------------------------------------------------------------------------ */

/* Every stored vector of one kind, with model ids and labels.  All arrays
 * belong to the struct.  Rows are ordered by model id. */
typedef struct fct_db_vectors {
    fct_desc_kind kind;
    uint32_t version, dim;
    size_t n;
    float *data;        /* n * dim */
    int64_t *ids;       /* n model ids */
    uint32_t *labels;   /* n class indices into label_names; FCT_NONE unlabelled */
    uint32_t n_labels;
    char **label_names; /* n_labels, sorted by strcmp */
    int64_t generation; /* of the snapshot the vectors were read from */
} fct_db_vectors;

/* Load all vectors of `kind` in one read snapshot.  A model without a vector
 * of that kind is left out.  FCT_ERR_MISMATCH when the stored vectors have
 * another version or dimension than this build computes.  Free with
 * fct_db_vectors_free (accepts NULL).  Cost: O(n * dim). */
int fct_db_vectors_new(fct_db_vectors **out, fct_db *db, fct_desc_kind kind);
void fct_db_vectors_free(fct_db_vectors *v);

/* ------------------------------------------------------------------------ */
/* Nearest-neighbour index                                                   */
/* ------------------------------------------------------------------------ */

typedef enum fct_db_method {
    FCT_DB_METHOD_AUTO = 0,  /* exact below opts.exact_below vectors, kd-forest above */
    FCT_DB_METHOD_EXACT = 1, /* linear scan, no file */
    FCT_DB_METHOD_KDTREE = 2 /* FLANN randomized kd-tree forest */
} fct_db_method;

typedef struct fct_db_index_opts {
    fct_db_method method;
    uint32_t exact_below; /* AUTO: linear scan below this many vectors (2000) */
    uint32_t trees;       /* kd-forest size (8) */
    int checks;           /* leaves visited per query (see docs/database.md) */
    int save;             /* write a rebuilt index file next to the database (1) */
} fct_db_index_opts;

/* Set *o (not NULL) to the defaults in the comments above: AUTO, exact
 * below 2000 vectors, 8 trees, the tuned checks, save on. */
void fct_db_index_opts_default(fct_db_index_opts *o);

typedef struct fct_db_index fct_db_index;

/*
 * Open the index of `kind`: load the vectors (fct_db_vectors_new), then for
 * the kd-forest look for "<db path>.<kind>.flann".  Its trailer (database
 * id, generation, vector count, dimension, checksums of the vectors and of
 * the FLANN payload) is verified before FLANN reads a byte of it; a missing,
 * stale, truncated, corrupt or other-database file is rebuilt (and saved
 * atomically when opts->save and the file's folder is writable) and a
 * one-line reason is written to notice (cap bytes; "" when the file was
 * used as is), ending in "rebuilt", or in "rebuilt in memory" when the file
 * could not be saved (index warns on that).  notice may be NULL.  `opts`
 * may be NULL (defaults).  The caller owns *out (fct_db_index_free), which
 * keeps no pointer to `db`.
 */
int fct_db_index_open(fct_db_index **out, char *notice, size_t notice_cap, fct_db *db, fct_desc_kind kind, const fct_db_index_opts *opts);

/* Accepts NULL. */
void fct_db_index_free(fct_db_index *ix);

/* The vectors the index searches (borrowed). */
const fct_db_vectors *fct_db_index_vectors(const fct_db_index *ix);

/* Method the index was opened with (EXACT below the threshold); a search
 * may still scan (see fct_db_index_search). */
fct_db_method fct_db_index_method(const fct_db_index *ix);

typedef struct fct_db_hit {
    int64_t id;     /* model id */
    size_t row;     /* row in fct_db_index_vectors() */
    float distance; /* L1 */
} fct_db_hit;

/*
 * The k nearest stored vectors to q (dim floats), nearest first, ties by
 * model id.  `exact` forces the linear scan (so does k > 250, where FLANN's
 * answers are unreliable).  Writes min(k, n) hits and returns that count or
 * a negative status.  Reentrant for one index used from several threads.
 */

/* fct_db_index_search, and the method that gave this answer to *used (may
 * be NULL): FCT_DB_METHOD_KDTREE only when FLANN's neighbours are the answer;
 * FCT_DB_METHOD_EXACT for the scan (an exact index, `exact`, k > 250, or FLANN
 * finding fewer than min(k, n) distinct models), so that what a caller
 * reports is what was done, whatever method the index was opened with. */
int fct_db_index_search(fct_db_hit *hits, fct_db_method *used, const fct_db_index *ix, const float *q, uint32_t k, int exact);

typedef enum fct_db_file_state {
    FCT_DB_FILE_MISSING = 0, /* no file: the next kd-tree search builds one */
    FCT_DB_FILE_CURRENT = 1, /* describes the database as it is */
    FCT_DB_FILE_STALE = 2,   /* its trailer is of another state: rebuilt when next opened */
    FCT_DB_FILE_BAD = 3      /* truncated, corrupt, unreadable or another database's */
} fct_db_file_state;

/*
 * What fct_db_index_open would find in the index file of `kind`, without
 * loading vectors or FLANN: its trailer and payload checksum against this
 * database's uid, generation, and count and dimension of `kind` vectors (in
 * the open read transaction, if any).  The checksum of the vectors
 * themselves is not compared (that needs every vector read), so a file
 * said current can still be refused by the open, never the other way.
 * Cost: reads a current file once, a stale one's trailer only (its payload
 * is never used, so it is not checksummed).  *state gets the verdict, why (cap bytes, may
 * be NULL) the reason as in the open's notice ("is stale (generation 3, 60
 * vectors; the database is at 4, 63 vectors)"), "" when current or missing.
 * Returns 0 or a negative status (a database failure).
 */
int fct_db_index_file_state(fct_db_file_state *state, char *why, size_t cap, fct_db *db, fct_desc_kind kind);

/* Path of the index file of `kind` for database path `db_path` into buf. */
int fct_db_index_file(char *buf, size_t cap, const char *db_path, fct_desc_kind kind);

#ifdef __cplusplus
}
#endif
#endif /* FACET_DB_H */
