/* Opening a database, as a straight sequence of steps (fct_db_open): check
 * the path, connect (and lock), read the schema probe (with a read-only
 * fallback for files this process cannot write), check the schema,
 * configure the connection, upgrade an old schema, read the database's id.
 * Also closing, the path and the busy timeout. */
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

/* The path names a regular file, or nothing where the database may be
 * created. */
static int check_path(const char *path, unsigned flags)
{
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
    return 0;
}

/* A handle with no connection yet. */
static int handle_new(fct_db **out, const char *path, unsigned flags)
{
    fct_db *db = calloc(1, sizeof *db);
    *out = db;
    if (!db) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    db->path = strdup(path);
    db->flags = flags;
    db->busy_ms = 10000;
    db->lock_fd = -1;
    if (!db->path) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    return 0;
}

/* Connect to the file: read-write (created when the flags ask) or
 * read-only, or with `uri` read-only as immutable.  A writer takes its
 * shared flock before the first read, which creates the write-ahead log
 * (the open has created a new file, so there is one to lock). */
static int connect(fct_db *db, const char *uri)
{
    unsigned flags = db->flags;
    int oflags = (flags & FCT_DB_READONLY)
                     ? SQLITE_OPEN_READONLY
                     : SQLITE_OPEN_READWRITE | ((flags & FCT_DB_CREATE) ? SQLITE_OPEN_CREATE : 0);
    int rc =
        uri ? sqlite3_open_v2(uri, &db->h,
                              SQLITE_OPEN_READONLY | SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX, NULL)
            : sqlite3_open_v2(db->path, &db->h, oflags | SQLITE_OPEN_NOMUTEX, NULL);
    if (rc != SQLITE_OK) return fcti_sql_fail(db, rc, "opening");
    sqlite3_extended_result_codes(db->h, 0);
    sqlite3_busy_timeout(db->h, db->busy_ms);
    if (!(flags & FCT_DB_READONLY) && db->lock_fd < 0) return take_flock(db, 0);
    return 0;
}

/* Did the last read fail because a writer killed mid-transaction left a
 * hot journal (or a WAL needing recovery) that a read-only connection may
 * not replay?  SQLite then answers "read-only" (or "cannot open"). */
static int needs_replay(const fct_db *db)
{
    int ext = sqlite3_extended_errcode(db->h) & 0xff;
    return (db->flags & FCT_DB_READONLY) && (ext == SQLITE_READONLY || ext == SQLITE_CANTOPEN);
}

/* Replay the log through a read-write connection, as the next writer would
 * do first.  Closes db's own connection.  Returns non-zero when it could. */
static int replay_log(fct_db *db)
{
    sqlite3 *w = NULL;
    int wrc = sqlite3_open_v2(db->path, &w, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, NULL);
    if (wrc == SQLITE_OK) {
        sqlite3_busy_timeout(w, db->busy_ms);
        wrc = sqlite3_exec(w, "SELECT count(*) FROM sqlite_master", NULL, NULL, NULL);
    }
    sqlite3_close_v2(w);
    sqlite3_close_v2(db->h);
    db->h = NULL;
    return wrc == SQLITE_OK;
}

/* The file is not writable here (another user's, a read-only mount): a
 * reader cannot create the shared-memory file WAL needs.  With no log
 * pending the main file holds every commit and is read as immutable (no
 * locks, no -shm), under the exclusive flock, so no facetdb writer is at
 * work meanwhile: a log found under it is a crashed writer's. */
static int connect_immutable(fct_db *db)
{
    int st = take_flock(db, 1);
    if (st) return st;
    if (wal_pending(db->path))
        return fct_error_set(FCT_ERR_DB,
                             "database '%s' needs recovery after a crashed writer, and this "
                             "process cannot write it: run facetdb index on it once where it "
                             "is writable",
                             db->path);
    char *uri = immutable_uri(db->path);
    if (!uri) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    st = connect(db, uri);
    free(uri);
    return st;
}

/* Connect and read the schema probe (fcti_schema_probe).  A read-only open
 * stopped by a crashed writer's log replays it once through a read-write
 * connection and reads again; where the file cannot be written it is read
 * as immutable instead, or the message says what is needed. */
static int connect_and_probe(fct_db *db, int64_t *probe)
{
    int st = connect(db, NULL);
    if (st) return st;
    if (!(st = fcti_schema_probe(db, probe)) || !needs_replay(db)) return st;
    if (replay_log(db)) st = connect(db, NULL);
    else st = connect_immutable(db);
    return st ? st : fcti_schema_probe(db, probe);
}

/* Switching to WAL needs the file to itself.  When two processes open a
 * new database at the same moment, each may hold the read lock the other
 * waits for, and SQLite answers BUSY at once rather than wait into a
 * deadlock (the busy handler is not called).  The other process is done
 * in milliseconds: retry within the busy timeout. */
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

/* Connection settings: WAL and synchronous for writers, foreign keys and
 * memory-mapped reads for all. */
static int configure(fct_db *db)
{
    int st;
    if (!(db->flags & FCT_DB_READONLY)) {
        /* WAL lets queries read while index writes; it must be switched on
         * outside a transaction, and sticks to the file. */
        if ((st = exec_retry_busy(db, "PRAGMA journal_mode = WAL", "switching to WAL"))) return st;
        /* NORMAL in WAL mode: a killed process loses nothing committed; a
         * power cut may lose the last commits but never corrupts. */
        if ((st = fcti_exec(db, "PRAGMA synchronous = NORMAL", "setting synchronous"))) return st;
    }
    if ((st = fcti_exec(db, "PRAGMA foreign_keys = ON", "enabling foreign keys"))) return st;
    /* Memory-mapped reads: loading 100k vectors without a copy per page. */
    return fcti_exec(db, "PRAGMA mmap_size = 1073741824", "mapping the file");
}

/* The random id written when the database was created (0 when absent). */
static int read_uid(fct_db *db)
{
    char buf[64];
    int found = 0;
    int st = fcti_setting_get(buf, sizeof buf, &found, db, "uid");
    if (!st) db->uid = found ? strtoull(buf, NULL, 16) : 0;
    return st;
}

int fct_db_open(fct_db **out, const char *path, unsigned flags)
{
    *out = NULL;
    int st = check_path(path, flags);
    if (st) return st;
    fct_db *db = NULL;
    int64_t probe = 0;
    int version = 0;
    if ((st = handle_new(&db, path, flags))) goto done;
    if ((st = connect_and_probe(db, &probe))) goto done;
    if ((st = fcti_schema_check(db, probe, &version))) goto done;
    if ((st = configure(db))) goto done;
    if ((st = fcti_schema_upgrade(db, version))) goto done;
    st = read_uid(db);
done:
    if (st) {
        fct_db_free(db);
        return st;
    }
    *out = db;
    return 0;
}

void fct_db_free(fct_db *db)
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
