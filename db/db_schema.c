/* Opening a database: schema creation and migrations (PRAGMA user_version),
 * WAL and busy timeout, transactions, settings, and the translation of
 * SQLite's result codes into fct_status at this boundary. */
#include "db_internal.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

int fcti_sql_fail(fct_db *db, int rc, const char *what)
{
    const char *path = db ? db->path : "?";
    const char *text = db && db->h ? sqlite3_errmsg(db->h) : sqlite3_errstr(rc);
    switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
        return fct_error_set(FCT_ERR_BUSY,
                             "database '%s' is locked by another process (waited %d ms): %s",
                             path, db ? db->busy_ms : 0, what);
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

static const char *const stmt_sql[FCTI_ST_COUNT] = {
    [FCTI_ST_SETTING_GET] = "SELECT value FROM settings WHERE key = ?1",
    [FCTI_ST_SETTING_SET] = "INSERT INTO settings(key, value) VALUES(?1, ?2) "
                            "ON CONFLICT(key) DO UPDATE SET value = excluded.value",
    [FCTI_ST_MODEL_BY_PATH] = "SELECT id FROM models WHERE path = ?1",
    [FCTI_ST_MODEL_INSERT] =
        "INSERT INTO models(path, name, label, hash, size, n_vertices, n_faces, n_triangles, "
        "area, volume, lo_x, lo_y, lo_z, hi_x, hi_y, hi_z, added) "
        "VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17)",
    [FCTI_ST_MODEL_UPDATE] =
        "UPDATE models SET path=?1, name=?2, label=?3, hash=?4, size=?5, n_vertices=?6, "
        "n_faces=?7, n_triangles=?8, area=?9, volume=?10, lo_x=?11, lo_y=?12, lo_z=?13, "
        "hi_x=?14, hi_y=?15, hi_z=?16, added=?17 WHERE id=?18",
    [FCTI_ST_MODEL_MOVE] = "UPDATE models SET path = ?1, name = ?2 WHERE id = ?3",
    [FCTI_ST_MODEL_LABEL] = "UPDATE models SET label = ?1 WHERE id = ?2",
    [FCTI_ST_MODEL_DELETE] = "DELETE FROM models WHERE id = ?1",
    [FCTI_ST_LEVEL_DELETE] = "DELETE FROM polygonizations WHERE model_id = ?1",
    [FCTI_ST_LEVEL_INSERT] =
        "INSERT INTO polygonizations(model_id, level, eps, v_in, f_in, v_out, n_polygons, "
        "polygon_space, n_loops, n_holes, area_in, area_out, dA_pct, volume_in, volume_out, "
        "dV_pct, compression) VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17)",
    [FCTI_ST_POLY_DELETE] = "DELETE FROM polygons WHERE model_id = ?1",
    [FCTI_ST_POLY_INSERT] =
        "INSERT INTO polygons(model_id, level, rank, area, area_share, perimeter, n_vertices, "
        "n_holes, n_triangles, compactness, elongation, nx, ny, nz, cx, cy, cz) "
        "VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,?17)",
    [FCTI_ST_DESC_DELETE] = "DELETE FROM descriptors WHERE model_id = ?1",
    [FCTI_ST_DESC_INSERT] = "INSERT INTO descriptors(model_id, kind, version, dim, data) "
                            "VALUES(?1, ?2, ?3, ?4, ?5)",
};

int fcti_stmt(fct_db *db, fcti_stmt_id id, sqlite3_stmt **out)
{
    if (!db->st[id]) {
        int rc = sqlite3_prepare_v3(db->h, stmt_sql[id], -1, SQLITE_PREPARE_PERSISTENT,
                                    &db->st[id], NULL);
        if (rc != SQLITE_OK) return fcti_sql_fail(db, rc, "preparing a statement");
    } else {
        sqlite3_reset(db->st[id]);
        sqlite3_clear_bindings(db->st[id]);
    }
    *out = db->st[id];
    return 0;
}

/* ---- schema ------------------------------------------------------------ */

/* migrations[v] brings a database from user_version v to v + 1. */
static const char *const migrations[FCT_DB_SCHEMA_VERSION] = {
    /* 0 -> 1: the first schema. */
    "CREATE TABLE settings(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
    "CREATE TABLE models("
    " id INTEGER PRIMARY KEY,"
    " path TEXT NOT NULL UNIQUE,"
    " name TEXT NOT NULL,"
    " label TEXT,"
    " hash INTEGER NOT NULL," /* XXH64 as a signed 64-bit integer */
    " size INTEGER NOT NULL,"
    " n_vertices INTEGER NOT NULL, n_faces INTEGER NOT NULL, n_triangles INTEGER NOT NULL,"
    " area REAL, volume REAL,"
    " lo_x REAL, lo_y REAL, lo_z REAL, hi_x REAL, hi_y REAL, hi_z REAL,"
    " added REAL NOT NULL);"
    "CREATE INDEX models_hash ON models(hash);"
    "CREATE TABLE polygonizations("
    " model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,"
    " level INTEGER NOT NULL," /* index into the settings' eps list */
    " eps REAL NOT NULL,"
    " v_in INTEGER, f_in INTEGER, v_out INTEGER, n_polygons INTEGER, polygon_space INTEGER,"
    " n_loops INTEGER, n_holes INTEGER, area_in REAL, area_out REAL, dA_pct REAL,"
    " volume_in REAL, volume_out REAL, dV_pct REAL, compression REAL,"
    " PRIMARY KEY(model_id, level)) WITHOUT ROWID;"
    "CREATE TABLE polygons("
    " model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,"
    " level INTEGER NOT NULL, rank INTEGER NOT NULL,"
    " area REAL, area_share REAL, perimeter REAL, n_vertices INTEGER, n_holes INTEGER,"
    " n_triangles INTEGER, compactness REAL, elongation REAL,"
    " nx REAL, ny REAL, nz REAL, cx REAL, cy REAL, cz REAL,"
    " PRIMARY KEY(model_id, level, rank)) WITHOUT ROWID;"
    "CREATE TABLE descriptors("
    " model_id INTEGER NOT NULL REFERENCES models(id) ON DELETE CASCADE,"
    " kind TEXT NOT NULL, version INTEGER NOT NULL, dim INTEGER NOT NULL,"
    " data BLOB NOT NULL," /* dim little-endian float32 */
    /* A rowid table: WITHOUT ROWID rows this large spill to one overflow
     * page each (7x the file size and load time, measured at 100k). */
    " PRIMARY KEY(kind, model_id));",
};

int fcti_scalar(fct_db *db, const char *sql, int64_t *out, const char *what)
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

static int read_user_version(fct_db *db, int *v)
{
    int64_t x = 0;
    int st = fcti_scalar(db, "PRAGMA user_version", &x, "reading the schema version");
    *v = (int)x;
    return st;
}

static uint64_t random_uid(void)
{
    uint64_t v = 0;
    int fd = open("/dev/urandom", O_RDONLY);
    if (fd >= 0) {
        if (read(fd, &v, sizeof v) != (ssize_t)sizeof v) v = 0;
        close(fd);
    }
    if (!v) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        uint64_t s = (uint64_t)ts.tv_sec * 1000000007ull ^ (uint64_t)ts.tv_nsec ^
                     (uint64_t)getpid() << 32;
        v = fct_rand_next(&s);
    }
    return v ? v : 1;
}

/* Switching to WAL needs the file to itself.  When two processes open a
 * new database at the same moment, each may hold the read lock the other
 * waits for, and SQLite answers BUSY at once rather than wait into a
 * deadlock (the busy handler is not called).  The other process is done
 * in milliseconds: retry within the busy timeout.  (cli_db_crash's schema
 * race failed 4 times in 40 without this once start-up got faster.) */
static int exec_retry_busy(fct_db *db, const char *sql, const char *what)
{
    double t0 = fct_time_now();
    for (;;) {
        int rc = sqlite3_exec(db->h, sql, NULL, NULL, NULL);
        if (rc == SQLITE_OK) return 0;
        if ((rc & 0xff) != SQLITE_BUSY || fct_time_now() - t0 > db->busy_ms / 1000.0)
            return fcti_sql_fail(db, rc, what);
        struct timespec ts = {0, 2000000};
        nanosleep(&ts, NULL);
    }
}

static int migrate(fct_db *db, int from)
{
    int st = fcti_exec(db, "BEGIN IMMEDIATE",
                       from == 0 ? "creating the schema" : "starting the schema upgrade");
    if (st) return st;
    /* Re-read under the write lock: another process may have migrated. */
    int v = from;
    if ((st = read_user_version(db, &v))) goto done;
    for (; v < FCT_DB_SCHEMA_VERSION; v++) {
        if ((st = fcti_exec(db, migrations[v], "upgrading the schema"))) goto done;
        if (v == 0) {
            char buf[32];
            snprintf(buf, sizeof buf, "%016llx", (unsigned long long)random_uid());
            if ((st = fcti_setting_set(db, "uid", buf))) goto done;
            if ((st = fcti_setting_set(db, "generation", "0"))) goto done;
            snprintf(buf, sizeof buf, "%.0f", (double)time(NULL));
            if ((st = fcti_setting_set(db, "created", buf))) goto done;
        }
    }
    char pragma[64];
    snprintf(pragma, sizeof pragma, "PRAGMA user_version = %d", FCT_DB_SCHEMA_VERSION);
    if ((st = fcti_exec(db, pragma, "writing the schema version"))) goto done;
    st = fcti_exec(db, "COMMIT", "committing the schema upgrade");
done:
    if (st) sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
    return st;
}

/* Is there a write-ahead log with content beside the database (commits not
 * yet in the main file, or a writer at work)? */
static int wal_pending(const char *path)
{
    size_t n = strlen(path);
    char *wal = malloc(n + 5);
    if (!wal) return 1;
    memcpy(wal, path, n);
    memcpy(wal + n, "-wal", 5);
    struct stat sb;
    int pending = stat(wal, &sb) == 0 && sb.st_size > 0;
    free(wal);
    return pending;
}

/* Readers that cannot write the file read it as immutable: no locks, no
 * -shm, so SQLite cannot tell them when a writer checkpoints into the main
 * file under them (torn pages read as "corrupt", or worse as other rows).
 * facetdb's own processes therefore also hold an flock() on the file for as
 * long as it is open: writers shared (SQLite orders them among themselves),
 * immutable readers exclusive.  flock() and SQLite's fcntl() locks do not
 * interact on Linux; the descriptor is closed only after SQLite's (closing
 * any descriptor of a file drops the process's fcntl locks on it).  Waits
 * up to the busy timeout.  Other programs writing the file take no part. */
static int take_flock(fct_db *db, int exclusive)
{
    int fd = open(db->path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return fct_error_set(FCT_ERR_IO, "cannot open database '%s': %s", db->path,
                             strerror(errno));
    double t0 = fct_time_now();
    while (flock(fd, (exclusive ? LOCK_EX : LOCK_SH) | LOCK_NB) != 0) {
        if ((errno != EWOULDBLOCK && errno != EINTR) ||
            fct_time_now() - t0 > db->busy_ms / 1000.0) {
            int e = errno;
            close(fd);
            if (e != EWOULDBLOCK && e != EINTR)
                return fct_error_set(FCT_ERR_IO, "cannot lock database '%s': %s", db->path,
                                     strerror(e));
            return fct_error_set(
                FCT_ERR_BUSY,
                exclusive ? "database '%s' is being written by another process (waited %d ms): "
                            "a reader that cannot write the file must wait for writers to end"
                          : "database '%s' is being read by a process that cannot write it "
                            "(waited %d ms): writers wait for such readers to end",
                db->path, db->busy_ms);
        }
        struct timespec ts = {0, 5000000};
        nanosleep(&ts, NULL);
    }
    db->lock_fd = fd;
    return 0;
}

/* "file:PATH?immutable=1" with PATH percent-encoded; NULL when out of
 * memory. */
static char *immutable_uri(const char *path)
{
    size_t n = strlen(path);
    char *u = malloc(3 * n + 32), *q = u;
    if (!u) return NULL;
    q += sprintf(q, "file:");
    for (const unsigned char *c = (const unsigned char *)path; *c; c++) {
        if (isalnum(*c) || strchr("/._-~", *c)) *q++ = (char)*c;
        else q += sprintf(q, "%%%02X", *c);
    }
    strcpy(q, "?immutable=1");
    return u;
}

int fct_db_open(fct_db **out, const char *path, unsigned flags)
{
    *out = NULL;
    if (!path || !*path) return fct_error_set(FCT_ERR_INVALID, "no database path given");
    struct stat sb;
    if (stat(path, &sb) != 0) {
        if (errno == ENOENT && !(flags & FCT_DB_CREATE))
            return fct_error_set(FCT_ERR_NOTFOUND, "database '%s' does not exist", path);
        if (errno != ENOENT)
            return fct_error_set(FCT_ERR_IO, "cannot open database '%s': %s", path,
                                 strerror(errno));
    } else if (!S_ISREG(sb.st_mode)) {
        return fct_error_set(FCT_ERR_INVALID, "database '%s' is not a regular file", path);
    }
    fct_db *db = calloc(1, sizeof *db);
    if (!db) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    db->path = strdup(path);
    db->flags = flags;
    db->busy_ms = 10000;
    db->lock_fd = -1;
    int st = 0;
    char *uri = NULL; /* set when the file is read as immutable (below) */
    if (!db->path) {
        st = fct_error_set(FCT_ERR_NOMEM, "out of memory");
        goto done;
    }
    int oflags = (flags & FCT_DB_READONLY) ? SQLITE_OPEN_READONLY
                                           : SQLITE_OPEN_READWRITE |
                                                 ((flags & FCT_DB_CREATE) ? SQLITE_OPEN_CREATE : 0);
    int v = 0, recovered = 0;
    int64_t n_tables = 0, vv = 0;
reopen:;
    int rc = uri ? sqlite3_open_v2(uri, &db->h, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI |
                                                     SQLITE_OPEN_NOMUTEX, NULL)
                 : sqlite3_open_v2(path, &db->h, oflags | SQLITE_OPEN_NOMUTEX, NULL);
    if (rc != SQLITE_OK) {
        st = fcti_sql_fail(db, rc, "opening");
        goto done;
    }
    sqlite3_extended_result_codes(db->h, 0);
    sqlite3_busy_timeout(db->h, db->busy_ms);
    /* Before the first read, which creates the write-ahead log (the open
     * itself has created a new file, so there is one to lock). */
    if (!(flags & FCT_DB_READONLY) && db->lock_fd < 0 && (st = take_flock(db, 0))) goto done;
    /* Version and table count from one snapshot: read apart, a schema
     * another process commits in between would look foreign. */
    if ((st = fcti_scalar(db,
                          "SELECT (SELECT user_version FROM pragma_user_version) * 4294967296 + "
                          "(SELECT count(*) FROM sqlite_master) * 8 + "
                          "(SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN "
                          "('settings', 'models', 'polygonizations', 'polygons', 'descriptors'))",
                          &vv, "reading the schema version"))) {
        /* A writer killed mid-transaction leaves a hot journal (or a WAL
         * needing recovery) that a read-only connection may not replay:
         * SQLite then answers "read-only".  Replaying it is what the next
         * writer would do first, so do it through a read-write connection
         * once, then read again; where the file cannot be written the
         * message says what is needed. */
        int ext = sqlite3_extended_errcode(db->h);
        if ((flags & FCT_DB_READONLY) && !uri &&
            ((ext & 0xff) == SQLITE_READONLY || (ext & 0xff) == SQLITE_CANTOPEN) && !recovered) {
            recovered = 1;
            sqlite3 *w = NULL;
            int wrc = sqlite3_open_v2(path, &w, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, NULL);
            if (wrc == SQLITE_OK) {
                sqlite3_busy_timeout(w, db->busy_ms);
                wrc = sqlite3_exec(w, "SELECT count(*) FROM sqlite_master", NULL, NULL, NULL);
            }
            sqlite3_close_v2(w);
            sqlite3_close_v2(db->h);
            db->h = NULL;
            if (wrc == SQLITE_OK) goto reopen;
            /* Not writable here (another user's file, a read-only
             * mount): a reader cannot create the shared-memory file WAL
             * needs.  With no log pending the main file holds every
             * commit, and is read as immutable (no locks, no -shm). */
            if ((st = take_flock(db, 1))) goto done;
            /* Under the lock no facetdb writer is at work: a log now is a
             * crashed writer's (below). */
            if (!wal_pending(path)) {
                st = (uri = immutable_uri(path)) ? 0 : fct_error_set(FCT_ERR_NOMEM, "out of memory");
                if (st) goto done;
                goto reopen;
            }
            st = fct_error_set(FCT_ERR_DB,
                               "database '%s' needs recovery after a crashed writer, and this "
                               "process cannot write it: run facetdb index on it once where it "
                               "is writable",
                               path);
        }
        goto done;
    }
    /* user_version may be negative (another program's): split by
     * division, not by a shift of a negative number. */
    int64_t low = vv & 0xffffffff;
    v = (int)((vv - low) / 4294967296);
    n_tables = low >> 3;
    int own_tables = (int)(low & 7);
    if (v < 0) {
        st = fct_error_set(FCT_ERR_DB,
                           "database '%s' has schema version %d, which no facetdb writes: not a "
                           "facetdb database, or corrupt",
                           path, v);
        goto done;
    }
    if (v >= 1 && v <= FCT_DB_SCHEMA_VERSION && own_tables != 5) {
        st = fct_error_set(FCT_ERR_DB,
                           "database '%s' says schema version %d but lacks facetdb's tables: not "
                           "a facetdb database, or corrupt",
                           path, v);
        goto done;
    }
    if (v > FCT_DB_SCHEMA_VERSION) {
        st = fct_error_set(FCT_ERR_VERSION,
                           "database '%s' has schema version %d, newer than this facetdb "
                           "(%s) understands (%d): use a newer facetdb",
                           path, v, FCT_VERSION_STRING, FCT_DB_SCHEMA_VERSION);
        goto done;
    }
    if (v == 0 && n_tables > 0) {
        st = fct_error_set(FCT_ERR_DB,
                           "database '%s' is an SQLite file of another application, not a "
                           "facetdb database",
                           path);
        goto done;
    }
    if (v == 0 && !(flags & FCT_DB_CREATE)) { /* before WAL: it would write the file */
        st = fct_error_set(FCT_ERR_DB, "database '%s' is empty (not indexed yet)", path);
        goto done;
    }
    if (!(flags & FCT_DB_READONLY)) {
        /* WAL lets queries read while index writes; it must be switched on
         * outside a transaction, and sticks to the file. */
        if ((st = exec_retry_busy(db, "PRAGMA journal_mode = WAL", "switching to WAL"))) goto done;
        /* NORMAL in WAL mode: a killed process loses nothing committed; a
         * power cut may lose the last commits but never corrupts. */
        if ((st = fcti_exec(db, "PRAGMA synchronous = NORMAL", "setting synchronous")))
            goto done;
    }
    if ((st = fcti_exec(db, "PRAGMA foreign_keys = ON", "enabling foreign keys"))) goto done;
    /* Memory-mapped reads: loading 100k vectors without a copy per page. */
    if ((st = fcti_exec(db, "PRAGMA mmap_size = 1073741824", "mapping the file"))) goto done;
    if (v < FCT_DB_SCHEMA_VERSION) {
        if (flags & FCT_DB_READONLY) {
            st = fct_error_set(FCT_ERR_VERSION,
                               "database '%s' has an old schema: open it once for writing "
                               "(facetdb index) to upgrade it",
                               path);
            goto done;
        }
        if ((st = migrate(db, v))) goto done;
    }
    char buf[64];
    int found = 0;
    if ((st = fcti_setting_get(db, "uid", buf, sizeof buf, &found))) goto done;
    db->uid = found ? strtoull(buf, NULL, 16) : 0;
done:
    free(uri);
    if (st) {
        fct_db_close(db);
        return st;
    }
    *out = db;
    return 0;
}

void fct_db_close(fct_db *db)
{
    if (!db) return;
    if (db->tx && db->h) sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
    for (int i = 0; i < FCTI_ST_COUNT; i++) sqlite3_finalize(db->st[i]);
    if (db->h) sqlite3_close_v2(db->h);
    if (db->lock_fd >= 0) close(db->lock_fd); /* after SQLite's: see take_flock */
    free(db->path);
    free(db);
}

const char *fct_db_path(const fct_db *db) { return db->path; }

void fct_db_set_busy_timeout(fct_db *db, int ms)
{
    db->busy_ms = ms;
    sqlite3_busy_timeout(db->h, ms);
}

/* ---- transactions ------------------------------------------------------ */

int fct_db_begin(fct_db *db)
{
    if (db->tx) return fct_error_set(FCT_ERR_INVALID, "a transaction is already open");
    int st = fcti_exec(db, "BEGIN IMMEDIATE", "starting a write transaction");
    if (st) return st;
    db->tx = FCTI_TX_WRITE;
    db->dirty = 0;
    return 0;
}

int fct_db_begin_read(fct_db *db)
{
    if (db->tx) return fct_error_set(FCT_ERR_INVALID, "a transaction is already open");
    int st = fcti_exec(db, "BEGIN DEFERRED", "starting a read transaction");
    if (st) return st;
    /* A deferred transaction takes its snapshot at the first read: read now. */
    int64_t g;
    db->tx = FCTI_TX_READ;
    if ((st = fct_db_generation(db, &g))) {
        fct_db_rollback(db);
        return st;
    }
    return 0;
}

int fct_db_commit(fct_db *db)
{
    if (!db->tx) return 0;
    int st = 0;
    if (db->tx == FCTI_TX_WRITE && db->dirty) {
        int64_t g = 0;
        int found = 0;
        char buf[32];
        if ((st = fcti_setting_get_i64(db, "generation", &g, &found))) goto done;
        snprintf(buf, sizeof buf, "%lld", (long long)(g + 1));
        if ((st = fcti_setting_set(db, "generation", buf))) goto done;
    }
    st = fcti_exec(db, "COMMIT", "committing");
done:
    if (st) sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
    db->tx = FCTI_TX_NONE;
    db->dirty = 0;
    return st;
}

int fct_db_rollback(fct_db *db)
{
    if (!db->tx) return 0;
    int rc = sqlite3_exec(db->h, "ROLLBACK", NULL, NULL, NULL);
    db->tx = FCTI_TX_NONE;
    db->dirty = 0;
    return rc == SQLITE_OK ? 0 : fcti_sql_fail(db, rc, "rolling back");
}

int fcti_autotx_begin(fct_db *db, int *own)
{
    *own = 0;
    if (db->tx == FCTI_TX_WRITE) return 0;
    if (db->tx == FCTI_TX_READ)
        return fct_error_set(FCT_ERR_INVALID, "write inside a read transaction");
    int st = fct_db_begin(db);
    if (!st) *own = 1;
    return st;
}

int fcti_autotx_end(fct_db *db, int own, int status)
{
    if (!own) return status;
    if (status) {
        fct_db_rollback(db);
        return status;
    }
    return fct_db_commit(db);
}

/* ---- settings ---------------------------------------------------------- */

int fcti_setting_get(fct_db *db, const char *key, char *buf, size_t cap, int *found)
{
    sqlite3_stmt *s = NULL;
    int st = fcti_stmt(db, FCTI_ST_SETTING_GET, &s);
    if (st) return st;
    *found = 0;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) {
        const char *v = (const char *)sqlite3_column_text(s, 0);
        int n = sqlite3_column_bytes(s, 0);
        /* A value cut to fit would be read as another value (a shorter
         * number, a params text missing its end): refuse it instead. */
        if ((size_t)n >= cap) {
            sqlite3_reset(s);
            return fct_error_set(FCT_ERR_LIMIT,
                                 "database '%s': setting '%s' is %d bytes long, more than the "
                                 "%zu this build reads",
                                 db->path, key, n, cap ? cap - 1 : 0);
        }
        memcpy(buf, v ? v : "", v ? (size_t)n + 1 : 1);
        *found = 1;
        rc = SQLITE_DONE;
    }
    sqlite3_reset(s);
    return rc == SQLITE_DONE ? 0 : fcti_sql_fail(db, rc, "reading settings");
}

int fcti_setting_get_i64(fct_db *db, const char *key, int64_t *out, int *found)
{
    char buf[64];
    int st = fcti_setting_get(db, key, buf, sizeof buf, found);
    if (st) return st;
    *out = 0;
    if (!*found) return 0;
    char *end = NULL;
    errno = 0;
    long long v = strtoll(buf, &end, 10);
    if (end == buf || *end || errno)
        return fct_error_set(FCT_ERR_DB,
                             "database '%s': setting '%s' is '%s', not an integer (corrupt?)",
                             db->path, key, buf);
    *out = v;
    return 0;
}

int fcti_setting_set(fct_db *db, const char *key, const char *value)
{
    sqlite3_stmt *s = NULL;
    int st = fcti_stmt(db, FCTI_ST_SETTING_SET, &s);
    if (st) return st;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, value, -1, SQLITE_STATIC);
    st = fcti_step_done(db, s, "writing settings");
    sqlite3_reset(s);
    return st;
}

int fct_db_setting_get(fct_db *db, const char *key, char *buf, size_t cap, int *found)
{
    int dummy;
    if (cap) buf[0] = '\0';
    if (!key) return fct_error_set(FCT_ERR_INVALID, "database '%s': no setting key", db->path);
    return fcti_setting_get(db, key, buf, cap, found ? found : &dummy);
}

int fct_db_setting_set(fct_db *db, const char *key, const char *value)
{
    if (!key || !value)
        return fct_error_set(FCT_ERR_INVALID, "database '%s': a setting needs a key and a value",
                             db->path);
    int own, st;
    if ((st = fcti_autotx_begin(db, &own))) return st;
    st = fcti_setting_set(db, key, value);
    return fcti_autotx_end(db, own, st);
}

int fct_db_generation(fct_db *db, int64_t *gen)
{
    int found = 0;
    return fcti_setting_get_i64(db, "generation", gen, &found);
}

/* "poly:1:dim,d2:1:dim" for every kind this build computes under p. */
static int kinds_text(const fct_desc_params *p, char *buf, size_t cap)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int k = 1; k < 64; k++) {
        const char *name = fct_desc_kind_name((fct_desc_kind)k);
        if (!name) break;
        int n = snprintf(buf + len, cap - len, "%s%s:%u:%u", len ? "," : "", name,
                         fct_desc_version((fct_desc_kind)k), fct_desc_dim((fct_desc_kind)k, p));
        if (n < 0 || (size_t)n >= cap - len) return FCT_ERR_LIMIT;
        len += (size_t)n;
    }
    return 0;
}

int fct_db_params_get(fct_db *db, fct_desc_params *p)
{
    char buf[1024];
    int found = 0;
    int st = fcti_setting_get(db, "params", buf, sizeof buf, &found);
    if (st) return st;
    if (!found)
        return fct_error_set(FCT_ERR_NOTFOUND, "database '%s' has no models yet (run facetdb index)",
                             db->path);
    st = fct_desc_params_parse(p, buf);
    if (st) return fct_error_prefix(st, "database settings");
    return 0;
}

int fct_db_params_check_set(fct_db *db, const fct_desc_params *p)
{
    char want[1024], have[1024], kinds[1024], have_kinds[1024];
    int found = 0, st;
    /* What is stored must read back (fct_db_params_get parses it): a rule
     * of 5 or a NaN eps was stored and left the database unsearchable.
     * Levels are told apart by eps, so a repeat is refused too (it would
     * store every polygonization twice). */
    if ((st = fct_desc_params_check(p))) return st;
    if ((st = fct_desc_params_format(p, want, sizeof want))) return st;
    if (kinds_text(p, kinds, sizeof kinds))
        return fct_error_set(FCT_ERR_LIMIT, "too many descriptor kinds");
    int own;
    if ((st = fcti_autotx_begin(db, &own))) return st;
    if ((st = fcti_setting_get(db, "params", have, sizeof have, &found))) goto done;
    if (!found) {
        if ((st = fcti_setting_set(db, "params", want))) goto done;
        if ((st = fcti_setting_set(db, "kinds", kinds))) goto done;
        char eps[256];
        size_t len = 0;
        eps[0] = '\0';
        for (uint32_t i = 0; i < p->n_eps && len < sizeof eps; i++)
            len += (size_t)snprintf(eps + len, sizeof eps - len, "%s%.17g", i ? "," : "",
                                    p->eps[i]);
        st = fcti_setting_set(db, "eps", eps);
        goto done;
    }
    if (strcmp(have, want) != 0) {
        fct_desc_params hp;
        if (!fct_desc_params_parse(&hp, have) && (hp.n_eps != p->n_eps ||
                                                  memcmp(hp.eps, p->eps, p->n_eps * sizeof(double))))
            st = fct_error_set(FCT_ERR_MISMATCH,
                               "database '%s' was indexed with other thresholds (%s); "
                               "use the same --eps, or a new database",
                               db->path, have);
        else
            st = fct_error_set(FCT_ERR_MISMATCH,
                               "database '%s' was indexed with other descriptor parameters "
                               "(%s, this build uses %s); re-index into a new database",
                               db->path, have, want);
        goto done;
    }
    if ((st = fcti_setting_get(db, "kinds", have_kinds, sizeof have_kinds, &found))) goto done;
    if (found && strcmp(have_kinds, kinds) != 0)
        st = fct_error_set(FCT_ERR_MISMATCH,
                           "database '%s' holds descriptors %s but this build computes %s; "
                           "re-index into a new database",
                           db->path, have_kinds, kinds);
done:
    return fcti_autotx_end(db, own, st);
}
