/* db_internal.h - shared by the db module's sources only (not installed, not included outside
 * db/).  The fct_db handle, its cached statements and the translation of
 * SQLite result codes into fct_status. */
#ifndef FACET_DB_INTERNAL_H
#define FACET_DB_INTERNAL_H

#include "facet_db.h"

#include <sqlite3.h>

/* Statements prepared once per handle (sqlite3_prepare_v3 PERSISTENT) and
 * reset after each use.  Every value reaches SQL through a bound parameter. */
typedef enum fcti_stmt_id {
    FCTI_ST_SETTING_GET,
    FCTI_ST_SETTING_SET,
    FCTI_ST_MODEL_BY_PATH,
    FCTI_ST_MODEL_INSERT,
    FCTI_ST_MODEL_UPDATE,
    FCTI_ST_MODEL_MOVE,
    FCTI_ST_MODEL_LABEL,
    FCTI_ST_MODEL_DELETE,
    FCTI_ST_LEVEL_DELETE,
    FCTI_ST_LEVEL_INSERT,
    FCTI_ST_POLY_DELETE,
    FCTI_ST_POLY_INSERT,
    FCTI_ST_DESC_DELETE,
    FCTI_ST_DESC_INSERT,
    FCTI_ST_COUNT
} fcti_stmt_id;

enum { FCTI_TX_NONE = 0, FCTI_TX_READ = 1, FCTI_TX_WRITE = 2 };

struct fct_db {
    sqlite3 *h;
    char *path;
    unsigned flags;
    int tx;       /* FCTI_TX_* */
    int dirty;    /* the open transaction changed descriptor rows */
    uint64_t uid; /* random id written at creation (settings 'uid') */
    int busy_ms;
    int lock_fd; /* flock()ed descriptor of the file, or -1 (fct_db_open) */
    sqlite3_stmt *st[FCTI_ST_COUNT];
};

/* Translate a SQLite failure into a status and message: "database 'P':
 * WHAT: <sqlite's text>", with BUSY/LOCKED -> FCT_ERR_BUSY and
 * NOTADB/CORRUPT -> FCT_ERR_DB "is not a facetdb database or is corrupt". */
int fcti_sql_fail(fct_db *db, int rc, const char *what);

/* The cached statement `id`, reset and with bindings cleared. */
int fcti_stmt(sqlite3_stmt **out, fct_db *db, fcti_stmt_id id);

/* Run SQL without results (schema, pragmas, transactions). */
int fcti_exec(fct_db *db, const char *sql, const char *what);

/* First column of the first row of `sql` as an integer. */
int fcti_scalar(int64_t *out, fct_db *db, const char *sql, const char *what);

/* Step a statement that returns no rows (SQLITE_DONE expected). */
int fcti_step_done(fct_db *db, sqlite3_stmt *st, const char *what);

/* settings table access (text values). */
int fcti_setting_get(char *buf, size_t cap, int *found, fct_db *db, const char *key);
int fcti_setting_set(fct_db *db, const char *key, const char *value);
int fcti_setting_get_i64(int64_t *out, int *found, fct_db *db, const char *key);

/* Implicit transaction around a single write when none is open:
 * *own is set when this call began one; finish with fcti_autotx_end. */
int fcti_autotx_begin(fct_db *db, int *own);
int fcti_autotx_end(fct_db *db, int own, int status);

/* The schema check of fct_db_open (db_schema.c): probe reads the schema
 * version and the table counts in one statement; check refuses what is not
 * a facetdb database this build understands and gives its version;
 * upgrade migrates an older schema (refused read-only). */
int fcti_schema_probe(fct_db *db, int64_t *probe);
int fcti_schema_check(fct_db *db, int64_t probe, int *version);
int fcti_schema_upgrade(fct_db *db, int version);

/* Number of stored vectors of `kind` (in the open transaction, if any). */
int fcti_vectors_count(int64_t *count, fct_db *db, fct_desc_kind kind);

#endif
