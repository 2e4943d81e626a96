/* The SQLite boundary: result codes translated into fct_status and a
 * message naming the database and what was being done, and the small
 * statement runners built on it (db_internal.h). */
#include "db_internal.h"

#include <errno.h>
#include <string.h>

int fcti_sql_fail(fct_db *db, int rc, const char *what)
{
    const char *path = db ? db->path : "?";
    const char *text = db && db->h ? sqlite3_errmsg(db->h) : sqlite3_errstr(rc);
    switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
        return fct_error_set(FCT_ERR_BUSY,
                             "database '%s' is locked by another process (waited %d ms): %s", path,
                             db ? db->busy_ms : 0, what);
    case SQLITE_NOTADB:
        return fct_error_set(FCT_ERR_DB, "database '%s' is not a facetdb database or is corrupt",
                             path);
    case SQLITE_CORRUPT: /* the header was sound: damage further in */
        return fct_error_set(FCT_ERR_DB,
                             "database '%s' is corrupt (%s: %s); 'facetdb info --check' lists "
                             "the damage",
                             path, what, text);
    case SQLITE_NOMEM: return fct_error_set(FCT_ERR_NOMEM, "database '%s': out of memory", path);
    case SQLITE_READONLY:
        return fct_error_set(FCT_ERR_DB, "database '%s' is read-only: %s", path, what);
    case SQLITE_FULL: return fct_error_set(FCT_ERR_IO, "database '%s': disk full: %s", path, what);
    case SQLITE_IOERR:
    case SQLITE_CANTOPEN: {
        /* "disk I/O error" alone hides a full disk or a lost mount. */
        int e = db && db->h ? sqlite3_system_errno(db->h) : 0;
        if (e == ENOSPC)
            return fct_error_set(FCT_ERR_IO, "database '%s': disk full: %s", path, what);
        if (e)
            return fct_error_set(FCT_ERR_IO, "database '%s': %s: %s (%s)", path, what, text,
                                 strerror(e));
        return fct_error_set(FCT_ERR_IO, "database '%s': %s: %s", path, what, text);
    }
    default: return fct_error_set(FCT_ERR_DB, "database '%s': %s: %s", path, what, text);
    }
}

int fcti_exec(fct_db *db, const char *sql, const char *what)
{
    int rc = sqlite3_exec(db->h, sql, NULL, NULL, NULL);
    return rc == SQLITE_OK ? 0 : fcti_sql_fail(db, rc, what);
}

int fcti_step_done(fct_db *db, sqlite3_stmt *st, const char *what)
{
    int rc = sqlite3_step(st);
    if (rc == SQLITE_DONE || rc == SQLITE_ROW) return 0;
    return fcti_sql_fail(db, rc, what);
}

int fcti_scalar(int64_t *out, fct_db *db, const char *sql, const char *what)
{
    sqlite3_stmt *st = NULL;
    int rc = sqlite3_prepare_v2(db->h, sql, -1, &st, NULL);
    if (rc == SQLITE_OK) rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) {
        *out = sqlite3_column_int64(st, 0);
        rc = SQLITE_OK;
    }
    sqlite3_finalize(st);
    return rc == SQLITE_OK ? 0 : fcti_sql_fail(db, rc, what);
}
