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
 *
 * Every function taking a fct_db needs a handle from fct_db_open (not
 * NULL); the others' NULL rules are given with each.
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

/* ---- Opening ------------------------------------------------------------- */

typedef struct fct_db fct_db;

enum {
    FCT_DB_CREATE = 1,  /* create the file (and the schema) when missing */
    FCT_DB_READONLY = 2 /* never write (queries, list, info) */
};

/*
 * Open (or with FCT_DB_CREATE create) the database at `path`; an older
 * schema is migrated (not read-only).  FCT_DB_READONLY works where the file
 * or its folder cannot be written (another user's database, a read-only
 * mount): through the writer's shared-memory file while one is at work,
 * else, with no write-ahead log pending, by reading the file as immutable,
 * under an flock() that facetdb's writers wait for (and it for them).
 *
 * out    receives the handle, to release with fct_db_free; NULL on failure.
 *        Not NULL.
 * path   the file; NULL or "" is FCT_ERR_INVALID.
 * flags  FCT_DB_CREATE, FCT_DB_READONLY or 0.
 * Returns 0; FCT_ERR_NOTFOUND when the file is missing and CREATE is not
 * given; FCT_ERR_DB when it is not a facetdb database (garbage, another
 * application's SQLite file), or is empty (no schema yet) and CREATE is not
 * given (the file is then left as it is); FCT_ERR_VERSION when its schema
 * is newer than this build's (or older, read-only); FCT_ERR_BUSY when a lock
 * is held past the busy timeout; FCT_ERR_IO, FCT_ERR_NOMEM.
 */
int fct_db_open(fct_db **out, const char *path, unsigned flags);

/* Close the database and release the handle; an open transaction is rolled
 * back.  db may be NULL. */
void fct_db_free(fct_db *db);

/* The path given to fct_db_open, borrowed from db. */
const char *fct_db_path(const fct_db *db);

/* How long a write waits for another process's lock, in milliseconds
 * (10000 from fct_db_open), before FCT_ERR_BUSY. */
void fct_db_set_busy_timeout(fct_db *db, int ms);

/* ---- Transactions -------------------------------------------------------- */

/* Start a write transaction (BEGIN IMMEDIATE: takes the write lock now,
 * waiting up to the busy timeout).  Writes outside a transaction run in
 * their own.  Returns 0, FCT_ERR_INVALID when a transaction is open,
 * FCT_ERR_BUSY or FCT_ERR_DB. */
int fct_db_begin(fct_db *db);

/* Start a read transaction: every read until fct_db_commit sees one
 * consistent snapshot, whatever other processes commit meanwhile.  Returns
 * 0, FCT_ERR_INVALID when a transaction is open, or FCT_ERR_DB. */
int fct_db_begin_read(fct_db *db);

/* Commit the open transaction, bumping the generation first when it changed
 * the set of descriptor vectors.  No transaction open: nothing to do.
 * Returns 0, FCT_ERR_BUSY, FCT_ERR_IO or FCT_ERR_DB (rolled back then). */
int fct_db_commit(fct_db *db);

/* Discard the open transaction (none open: nothing to do).  Returns 0 or
 * FCT_ERR_DB. */
int fct_db_rollback(fct_db *db);

/* ---- Settings ------------------------------------------------------------ */

/* The descriptor parameters fixed by the first index into *p (not NULL).
 * Returns 0, FCT_ERR_NOTFOUND when none are stored yet, FCT_ERR_DB. */
int fct_db_params_get(fct_desc_params *p, fct_db *db);

/*
 * Store the descriptor parameters (and the kind, version and dimension of
 * every kind this build computes) when the database has none yet;
 * otherwise compare them with the stored ones.  Runs in the open write
 * transaction, or in its own.
 *
 * p  not NULL; must pass fct_desc_params_check (FCT_ERR_INVALID naming
 *    the field, a repeated eps too).
 * Returns 0; FCT_ERR_MISMATCH naming the difference (another eps list,
 * other descriptor parameters, or a descriptor version changed since the
 * vectors were written: the database must be re-indexed); FCT_ERR_INVALID,
 * FCT_ERR_BUSY, FCT_ERR_DB.
 */
int fct_db_params_check_set(fct_db *db, const fct_desc_params *p);

/*
 * Read a free-form setting (key/value text, e.g. "max_polygons").
 *
 * buf    receives the value, NUL-terminated, in cap bytes; "" when the key
 *        is absent or on failure (never a cut value).  Not NULL.
 * found  set to 1 when the key is present, else 0; may be NULL.
 * key    NULL is FCT_ERR_INVALID.
 * Returns 0, FCT_ERR_LIMIT for a value of cap bytes or more,
 * FCT_ERR_INVALID or FCT_ERR_DB.
 */
int fct_db_setting_get(char *buf, size_t cap, int *found, fct_db *db, const char *key);

/* Write a free-form setting, in the open write transaction or its own.  A
 * NULL key or value is FCT_ERR_INVALID.  Returns 0, FCT_ERR_INVALID,
 * FCT_ERR_BUSY or FCT_ERR_DB. */
int fct_db_setting_set(fct_db *db, const char *key, const char *value);

/* The generation, bumped by every commit that changes the descriptor set,
 * into *gen (not NULL).  Returns 0 or FCT_ERR_DB. */
int fct_db_generation(int64_t *gen, fct_db *db);

/* ---- Models -------------------------------------------------------------- */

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
    double added; /* Unix time it was (re)indexed */
} fct_db_model;

/* One polygonization of a model: the report and its area-sorted polygons. */
typedef struct fct_db_level {
    fct_poly_report report; /* report.eps is the threshold */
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
 * with the same path (which keeps its id).  Runs in the open write
 * transaction, or in its own when none is open; a model is always written
 * whole or not at all.
 *
 * id        receives the model's id; may be NULL.
 * replaced  set to 1 when a model with that path existed when the row was
 *           written (its rows were replaced under its id: an update), 0
 *           when the model was added; may be NULL.  What a caller decided
 *           from an earlier read may be out of date by then: another
 *           process may have added or removed the path meanwhile.
 * e         the model, read only; NULL or without a path is
 *           FCT_ERR_INVALID.
 * Returns 0, FCT_ERR_INVALID, FCT_ERR_BUSY, FCT_ERR_IO or FCT_ERR_DB.
 * Cost: one row per level, polygon and vector.
 */
int fct_db_put(int64_t *id, int *replaced, fct_db *db, const fct_db_entry *e);

/* Give model `id` a new path and name (a moved file), in the open write
 * transaction or its own.  path NULL is FCT_ERR_INVALID.  Returns 0,
 * FCT_ERR_NOTFOUND when there is no such model, FCT_ERR_INVALID,
 * FCT_ERR_BUSY or FCT_ERR_DB. */
int fct_db_move(fct_db *db, int64_t id, const char *path, const char *name);

/* Set the class of model `id` (label NULL: clear it), in the open write
 * transaction or its own.  Returns 0, FCT_ERR_NOTFOUND, FCT_ERR_BUSY or
 * FCT_ERR_DB. */
int fct_db_set_label(fct_db *db, int64_t id, const char *label);

/* Delete model `id` and all its rows, in the open write transaction or its
 * own.  Returns 0, FCT_ERR_NOTFOUND when absent, FCT_ERR_BUSY or
 * FCT_ERR_DB. */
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

/*
 * The stored models matching a filter, ordered by id.
 *
 * out  receives the list (strings included), to release with
 *      fct_db_models_free; NULL on failure.  Not NULL.
 * f    NULL: every model.
 * Returns 0, FCT_ERR_NOMEM or FCT_ERR_DB.  Cost: one pass over the models
 * table (a path or id filter: one row).
 */
int fct_db_models_new(fct_db_models **out, fct_db *db, const fct_db_filter *f);

/* Release a list of models and its strings.  m may be NULL. */
void fct_db_models_free(fct_db_models *m);

/* What fct_db_polygons_foreach calls for each polygon: ctx as given, the
 * model, the threshold of its level and the polygon (borrowed for the call).
 * Returns 0 to go on, anything else to stop. */
typedef int (*fct_db_polygon_fn)(void *ctx, int64_t model_id, double eps,
                                 const fct_sig_polygon *poly);
/*
 * Call fn for every stored polygon of a model, in the order model id, eps
 * (as listed in the settings), rank.
 *
 * model_id  0: every model.
 * fn        not NULL; ctx is passed to it as is (may be NULL).
 * Returns 0, what fn returned to stop, or FCT_ERR_DB.  Cost: one pass over
 * the polygons of the model(s).
 */
int fct_db_polygons_foreach(fct_db *db, int64_t model_id, fct_db_polygon_fn fn, void *ctx);

/*
 * The stored reports of a model, in eps order.  Only the fields the
 * database keeps are set (eps, v_in, f_in, v_out, n_polygons,
 * polygon_space, n_loops, n_holes, area/volume in and out, dA_pct, dV_pct,
 * compression); the others are 0.
 *
 * out  receives out[0 .. min(cap, levels)); may be NULL when cap is 0.
 * Returns the number of levels, or FCT_ERR_DB.
 */
int fct_db_reports_get(fct_poly_report *out, uint32_t cap, fct_db *db, int64_t model_id);

/* Run SQLite's integrity check.  Returns 0 when it reports "ok", else
 * FCT_ERR_DB with its first complaint.  Cost: reads the whole file. */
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

/* The summary of the database into *out (not NULL), from one read (in the
 * open read transaction, if any).  Returns 0 or FCT_ERR_DB.  Cost: five
 * count(*) queries, two of them over every polygon and vector row (linear
 * in the database), and a stat of the file and its write-ahead log. */
int fct_db_info_get(fct_db_info *out, fct_db *db);

/* ---- Vectors ------------------------------------------------------------- */

/* Every stored vector of one kind, with model ids and labels.  All arrays
 * belong to the struct.  Rows are ordered by model id. */
typedef struct fct_db_vectors {
    fct_desc_kind kind;
    uint32_t version, dim;
    size_t n;
    float *data;      /* n * dim */
    int64_t *ids;     /* n model ids */
    uint32_t *labels; /* n class indices into label_names; FCT_NONE unlabelled */
    uint32_t n_labels;
    char **label_names; /* n_labels, sorted by strcmp */
    int64_t generation; /* of the snapshot the vectors were read from */
} fct_db_vectors;

/*
 * Every stored vector of one kind, read in one snapshot (the open read
 * transaction, or one of its own).  A model without a vector of that kind
 * is left out.
 *
 * out   receives them, to release with fct_db_vectors_free; NULL on
 *       failure.  Not NULL.
 * kind  an unknown kind is FCT_ERR_INVALID.
 * Returns 0; FCT_ERR_MISMATCH when the stored vectors have another version
 * or dimension than this build computes; FCT_ERR_NOTFOUND when nothing is
 * indexed yet; FCT_ERR_INVALID, FCT_ERR_NOMEM, FCT_ERR_DB.  Cost:
 * O(n * dim).
 */
int fct_db_vectors_new(fct_db_vectors **out, fct_db *db, fct_desc_kind kind);

/* Release vectors and their arrays.  v may be NULL. */
void fct_db_vectors_free(fct_db_vectors *v);

/* ---- Nearest-neighbour index --------------------------------------------- */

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
 * atomically when opts->save and the file's folder is writable).
 *
 * out         receives the index, to release with fct_db_index_free; it
 *             keeps no pointer to db.  NULL on failure.  Not NULL.
 * notice      receives a one-line reason when the file was rebuilt, ending
 *             in "rebuilt", or in "rebuilt in memory" when it could not be
 *             saved; "" when the file was used as is.  notice_cap bytes; may
 *             be NULL.
 * opts        NULL: fct_db_index_opts_default.
 * Returns 0, the errors of fct_db_vectors_new, FCT_ERR_INDEX when FLANN
 * cannot be loaded or build the forest, FCT_ERR_NOMEM.  Cost: O(n * dim)
 * to load; a rebuild builds the forest, O(n log n * trees).
 */
int fct_db_index_open(fct_db_index **out, char *notice, size_t notice_cap, fct_db *db,
                      fct_desc_kind kind, const fct_db_index_opts *opts);

/* Release an index.  ix may be NULL. */
void fct_db_index_free(fct_db_index *ix);

/* The vectors the index searches, borrowed from ix (not NULL). */
const fct_db_vectors *fct_db_index_vectors(const fct_db_index *ix);

/* The method ix (not NULL) was opened with (EXACT below the threshold); a
 * search may still scan (see fct_db_index_search). */
fct_db_method fct_db_index_method(const fct_db_index *ix);

typedef struct fct_db_hit {
    int64_t id;     /* model id */
    size_t row;     /* row in fct_db_index_vectors() */
    float distance; /* L1 */
} fct_db_hit;

/*
 * The k nearest stored vectors to q, nearest first, ties by model id.
 * Reentrant for one index used from several threads.
 *
 * hits   receives min(k, n) hits; room for k.  Not NULL.
 * used   receives the method that gave this answer: FCT_DB_METHOD_KDTREE
 *        only when FLANN's neighbours are the answer, FCT_DB_METHOD_EXACT
 *        for the scan (an exact index, `exact`, k > 250, or FLANN finding
 *        fewer than min(k, n) distinct models), so that what a caller
 *        reports is what was done.  May be NULL.
 * ix     not NULL.
 * q      the query, dim floats of the index's kind; not NULL.
 * exact  non-zero forces the linear scan (so does k > 250, where FLANN's
 *        answers are unreliable).
 * Returns the number of hits, or FCT_ERR_INDEX.  Cost: O(n * dim) for the
 * scan (rows far from the query stop early), about O(checks * dim) for
 * the forest.
 */
int fct_db_index_search(fct_db_hit *hits, fct_db_method *used, const fct_db_index *ix,
                        const float *q, uint32_t k, int exact);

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
 *
 * state  receives the verdict; not NULL.
 * why    receives the reason as in the open's notice ("is stale
 *        (generation 3, 60 vectors; the database is at 4, 63 vectors)"),
 *        "" when current or missing; cap bytes.  May be NULL.
 * Returns 0, or FCT_ERR_INVALID (an unknown kind) or FCT_ERR_DB.  Cost:
 * reads a current file once, a stale one's trailer only (its payload is
 * never used, so it is not checksummed).
 */
int fct_db_index_file_state(fct_db_file_state *state, char *why, size_t cap, fct_db *db,
                            fct_desc_kind kind);

/* The path of the index file of `kind` for the database at db_path into buf
 * (cap bytes, not NULL).  Returns 0; FCT_ERR_INVALID for an unknown kind or
 * a NULL or empty db_path; FCT_ERR_LIMIT when cap is too small. */
int fct_db_index_file(char *buf, size_t cap, const char *db_path, fct_desc_kind kind);

#ifdef __cplusplus
}
#endif
#endif /* FACET_DB_H */
