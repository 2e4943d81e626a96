/* facetdb index: add a collection of model files to a shape database.
 *
 * Worker threads read, hash and analyse files; the main thread is the one
 * writer to SQLite and commits a batch every 16 models or every second, so a
 * crash loses at most the open batch and never half a model.  Files are
 * identified by content hash (XXH64): unchanged ones are skipped, changed
 * ones re-indexed under the same id, moved ones (same hash, the old path
 * gone) get their new path without being analysed again. */
#include "cli.h"
#include "pipeline.h"

#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

const char cmd_index_usage[] =
    "usage: facetdb index DIR|FILE... --db DB [--labels labels.csv] [--jobs N]\n"
    "                     [--eps 0.985,0.945,0.905] [--batch N] [--max-polygons N]\n"
    "                     [--verbose]\n"
    "\n"
    "Add every mesh file (.off .ply .obj .stl, any case) under the folders, and the\n"
    "files named, to the shape database DB (created when missing).  Files are known\n"
    "by their content hash: unchanged files are skipped, changed ones re-indexed,\n"
    "moved ones updated.  A file that fails is reported and the rest go on.\n"
    "\n"
    "  --db DB          the database file (required)\n"
    "  --labels CSV     'file,class' rows; file relative to the CSV's folder, or a\n"
    "                   bare file name.  An empty class, or two classes for one\n"
    "                   file, is an error; files without a row are indexed\n"
    "                   unlabelled (with a warning)\n"
    "  --jobs N         analysis threads (default: all cores)\n"
    "  --eps LIST       thresholds of the polygonizations (default 0.985,0.945,0.905);\n"
    "                   fixed by the first index of a database\n"
    "  --batch N        models per transaction (default 16; also every second)\n"
    "  --max-polygons N polygons stored per model and eps, largest first (default\n"
    "                   128, 0 = all); fixed by the first index like --eps\n"
    "  -v, --verbose    print 'added|updated|moved PATH' once each model is committed\n";

/* ---- the file list ------------------------------------------------------ */

typedef struct strvec {
    char **s;
    size_t n, cap;
} strvec;

static int strvec_push(strvec *v, char *s)
{
    if (!s) return -1;
    if (v->n == v->cap) {
        size_t nc = v->cap ? 2 * v->cap : 256;
        char **ns = realloc(v->s, nc * sizeof *ns);
        if (!ns) {
            free(s);
            return -1;
        }
        v->s = ns;
        v->cap = nc;
    }
    v->s[v->n++] = s;
    return 0;
}

static void strvec_free(strvec *v)
{
    for (size_t i = 0; i < v->n; i++) free(v->s[i]);
    free(v->s);
}

static int cmp_strp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Recursive walk; symbolic links to folders are not followed (no cycles).
 * -1 when `dir` itself cannot be read (counted in *n_errors like the
 * folders below it that cannot). */
static int walk(const char *dir, strvec *out, int *n_errors)
{
    DIR *d = opendir(dir);
    if (!d) {
        cli_error("cannot read folder '%s': %s", dir, strerror(errno));
        (*n_errors)++;
        return -1;
    }
    struct dirent *de;
    while ((de = readdir(d))) {
        if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, "..")) continue;
        size_t len = strlen(dir) + strlen(de->d_name) + 2;
        char *p = malloc(len);
        if (!p) break;
        snprintf(p, len, "%s/%s", dir, de->d_name);
        struct stat sb;
        if (lstat(p, &sb) == 0 && S_ISDIR(sb.st_mode)) {
            walk(p, out, n_errors);
        } else if (stat(p, &sb) == 0 && S_ISREG(sb.st_mode) &&
                   fct_format_from_path(de->d_name) != FCT_FMT_AUTO) {
            char *abs = realpath(p, NULL);
            if (abs) strvec_push(out, abs);
        }
        free(p);
    }
    closedir(d);
    return 0;
}

/* ---- labels.csv --------------------------------------------------------- */

typedef struct label_row {
    char *abs;   /* resolved path of the file, or NULL */
    char *base;  /* last component of the file field */
    char *label;
    char *field; /* the file as the row wrote it */
    size_t line; /* in the CSV */
    int used;    /* some file being indexed took its class */
} label_row;

typedef struct labels {
    label_row *r;
    size_t n;
    size_t *by_abs, n_abs;   /* rows with a resolved path, by path then line */
    size_t *by_base, n_base; /* the others (bare or missing files), by name then line */
    size_t n_extra, extra_line; /* rows with columns after the class; the first */
} labels;

/* One CSV field (RFC 4180 quotes) starting at *p; advances past its
 * separator.  Returns a malloc'ed string. */
static char *csv_field(const char **p, const char *end, int *eol)
{
    const char *s = *p;
    size_t cap = 64, n = 0;
    char *out = malloc(cap);
    if (!out) return NULL;
    int quoted = s < end && *s == '"';
    if (quoted) s++;
    while (s < end) {
        char c = *s;
        if (quoted) {
            if (c == '"') {
                if (s + 1 < end && s[1] == '"') {
                    s++;
                } else {
                    quoted = 0;
                    s++;
                    continue;
                }
            }
        } else if (c == ',' || c == '\n' || c == '\r') {
            break;
        }
        if (n + 2 > cap) {
            char *no = realloc(out, cap *= 2);
            if (!no) {
                free(out);
                return NULL;
            }
            out = no;
        }
        out[n++] = c;
        s++;
    }
    out[n] = '\0';
    *eol = s >= end || *s != ',';
    if (s < end && *s == ',') s++;
    else {
        if (s < end && *s == '\r') s++;
        if (s < end && *s == '\n') s++;
    }
    *p = s;
    return out;
}

/* qsort has no context argument: the rows being sorted. */
static const label_row *sort_rows;

static int cmp_by_abs(const void *a, const void *b)
{
    const label_row *x = &sort_rows[*(const size_t *)a], *y = &sort_rows[*(const size_t *)b];
    int c = strcmp(x->abs, y->abs);
    return c ? c : (x->line > y->line) - (x->line < y->line);
}

static int cmp_by_base(const void *a, const void *b)
{
    const label_row *x = &sort_rows[*(const size_t *)a], *y = &sort_rows[*(const size_t *)b];
    int c = strcmp(x->base, y->base);
    return c ? c : (x->line > y->line) - (x->line < y->line);
}

/* Sort the rows of one kind and refuse two rows that give one file two
 * classes (the same class twice is only a repeat). */
static int labels_sort(labels *L, const char *csv, int by_abs)
{
    size_t *ix = by_abs ? L->by_abs : L->by_base, n = by_abs ? L->n_abs : L->n_base;
    sort_rows = L->r;
    qsort(ix, n, sizeof *ix, by_abs ? cmp_by_abs : cmp_by_base);
    for (size_t i = 1; i < n; i++) {
        const label_row *a = &L->r[ix[i - 1]], *b = &L->r[ix[i]];
        if (strcmp(by_abs ? a->abs : a->base, by_abs ? b->abs : b->base)) continue;
        if (strcmp(a->label, b->label))
            return fct_error_set(FCT_ERR_PARSE,
                                 "cannot use '%s': line %zu gives '%s' the class '%s', line %zu "
                                 "gave it '%s'",
                                 csv, b->line, by_abs ? b->abs : b->base, b->label, a->line,
                                 a->label);
    }
    return FCT_OK;
}

static int labels_load(labels *L, const char *csv)
{
    void *data;
    size_t size;
    memset(L, 0, sizeof *L);
    int st = pipeline_read_file(csv, &data, &size);
    if (st) return st;
    char *dir = strdup(csv);
    char *slash = dir ? strrchr(dir, '/') : NULL;
    if (slash) *slash = '\0';
    const char *p = data, *end = p + size;
    size_t cap = 0, line = 0;
    while (p < end && !st) {
        int eol = 0;
        line++;
        char *file = csv_field(&p, end, &eol);
        char *label = eol ? NULL : csv_field(&p, end, &eol);
        if (!eol) {
            if (!L->n_extra++) L->extra_line = line;
            while (!eol) free(csv_field(&p, end, &eol));
        }
        if (!file || !*file || (line == 1 && label && !strcmp(file, "file"))) {
            free(file);
            free(label);
            continue;
        }
        if (!label || !*label) {
            st = fct_error_set(FCT_ERR_PARSE, "cannot read '%s': line %zu: %s for '%s'", csv, line,
                               label ? "empty class" : "no class column", file);
            free(file);
            free(label);
            break;
        }
        if (L->n == cap) {
            cap = cap ? 2 * cap : 256;
            label_row *nr = realloc(L->r, cap * sizeof *nr);
            if (!nr) {
                free(file);
                free(label);
                st = fct_error_set(FCT_ERR_NOMEM, "out of memory");
                break;
            }
            L->r = nr;
        }
        label_row *r = &L->r[L->n++];
        memset(r, 0, sizeof *r);
        char *b = strrchr(file, '/');
        r->base = strdup(b ? b + 1 : file);
        r->label = label;
        r->line = line;
        r->field = file;
        if (file[0] == '/') {
            r->abs = realpath(file, NULL);
        } else {
            size_t len = strlen(slash ? dir : ".") + strlen(file) + 2;
            char *full = malloc(len);
            if (full) {
                snprintf(full, len, "%s/%s", slash ? dir : ".", file);
                r->abs = realpath(full, NULL);
                free(full);
            }
        }
        if (!r->base) st = fct_error_set(FCT_ERR_NOMEM, "out of memory");
    }
    free(data);
    free(dir);
    if (st) return st;
    L->by_abs = malloc((L->n + 1) * sizeof *L->by_abs);
    L->by_base = malloc((L->n + 1) * sizeof *L->by_base);
    if (!L->by_abs || !L->by_base) return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < L->n; i++) {
        if (L->r[i].abs) L->by_abs[L->n_abs++] = i;
        else L->by_base[L->n_base++] = i;
    }
    if ((st = labels_sort(L, csv, 1))) return st;
    return labels_sort(L, csv, 0);
}

/* The first of the rows whose key is `key` in ix (sorted), or NULL. */
static label_row *labels_search(const labels *L, const size_t *ix, size_t n, const char *key,
                                int by_abs)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        const label_row *r = &L->r[ix[mid]];
        if (strcmp(by_abs ? r->abs : r->base, key) < 0) lo = mid + 1;
        else hi = mid;
    }
    if (lo == n) return NULL;
    label_row *r = &L->r[ix[lo]];
    return strcmp(by_abs ? r->abs : r->base, key) ? NULL : r;
}

/* The row that labels the file at `abs`: the one naming that very file,
 * else one naming a file of the same name that does not exist where the
 * row says (a bare name).  O(log rows). */
static label_row *labels_find(const labels *L, const char *abs)
{
    label_row *r = labels_search(L, L->by_abs, L->n_abs, abs, 1);
    if (r) return r;
    const char *b = strrchr(abs, '/');
    return labels_search(L, L->by_base, L->n_base, b ? b + 1 : abs, 0);
}

/* A row that repeats a used one (same file, same class) is used too. */
static void labels_share_use(labels *L, int by_abs)
{
    const size_t *ix = by_abs ? L->by_abs : L->by_base;
    size_t n = by_abs ? L->n_abs : L->n_base;
    for (size_t i = 0, j; i < n; i = j) {
        int used = 0;
        const char *key = by_abs ? L->r[ix[i]].abs : L->r[ix[i]].base;
        for (j = i; j < n && !strcmp(by_abs ? L->r[ix[j]].abs : L->r[ix[j]].base, key); j++)
            used |= L->r[ix[j]].used;
        for (size_t k = i; k < j; k++) L->r[ix[k]].used = used;
    }
}

static void labels_free(labels *L)
{
    for (size_t i = 0; i < L->n; i++) {
        free(L->r[i].abs);
        free(L->r[i].base);
        free(L->r[i].label);
        free(L->r[i].field);
    }
    free(L->r);
    free(L->by_abs);
    free(L->by_base);
}

/* ---- the snapshot of what the database held at the start ---------------- */

typedef struct snapshot {
    fct_db_models *m;
    size_t *by_path, *by_hash; /* indices into m->items */
    int *claimed;              /* a moved model may be claimed by one new path */
} snapshot;

static const fct_db_models *sort_models;
static int cmp_by_path(const void *a, const void *b)
{
    return strcmp(sort_models->items[*(const size_t *)a].path,
                  sort_models->items[*(const size_t *)b].path);
}
static int cmp_by_hash(const void *a, const void *b)
{
    uint64_t x = sort_models->items[*(const size_t *)a].hash;
    uint64_t y = sort_models->items[*(const size_t *)b].hash;
    return x < y ? -1 : x > y;
}

static int snapshot_load(snapshot *s, fct_db *db)
{
    memset(s, 0, sizeof *s);
    int st = fct_db_models_get(&s->m, db, NULL);
    if (st) return st;
    size_t n = s->m->n ? s->m->n : 1;
    s->by_path = malloc(n * sizeof(size_t));
    s->by_hash = malloc(n * sizeof(size_t));
    s->claimed = calloc(n, sizeof(int));
    if (!s->by_path || !s->by_hash || !s->claimed)
        return fct_error_set(FCT_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < s->m->n; i++) s->by_path[i] = s->by_hash[i] = i;
    sort_models = s->m;
    qsort(s->by_path, s->m->n, sizeof(size_t), cmp_by_path);
    qsort(s->by_hash, s->m->n, sizeof(size_t), cmp_by_hash);
    return 0;
}

static const fct_db_model *snapshot_path(const snapshot *s, const char *path)
{
    size_t lo = 0, hi = s->m->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        int c = strcmp(s->m->items[s->by_path[mid]].path, path);
        if (c == 0) return &s->m->items[s->by_path[mid]];
        if (c < 0) lo = mid + 1;
        else hi = mid;
    }
    return NULL;
}

/* A stored model with this hash whose file is gone, claimed for a move. */
static const fct_db_model *snapshot_claim_moved(snapshot *s, uint64_t hash)
{
    size_t lo = 0, hi = s->m->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (s->m->items[s->by_hash[mid]].hash < hash) lo = mid + 1;
        else hi = mid;
    }
    for (; lo < s->m->n && s->m->items[s->by_hash[lo]].hash == hash; lo++) {
        size_t i = s->by_hash[lo];
        if (access(s->m->items[i].path, F_OK) == 0) continue;
        if (__atomic_exchange_n(&s->claimed[i], 1, __ATOMIC_ACQ_REL) == 0) return &s->m->items[i];
    }
    return NULL;
}

static void snapshot_free(snapshot *s)
{
    fct_db_models_free(s->m);
    free(s->by_path);
    free(s->by_hash);
    free(s->claimed);
}

/* ---- jobs ---------------------------------------------------------------- */

typedef enum action { ACT_SKIP, ACT_LABEL, ACT_MOVE, ACT_PUT, ACT_FAIL } action;

typedef struct job {
    const char *path;
    action act;
    int existed;       /* the path was in the database when written (update, not add) */
    int64_t id;        /* ACT_MOVE / ACT_LABEL: the stored model */
    uint64_t hash;
    int64_t size;
    const char *label; /* borrowed from the labels or the snapshot */
    const char *csv_label; /* the labels file's class for it, or NULL */
    char *error;
    pipeline_model m;
} job;

typedef struct shared {
    job *jobs;
    size_t n;
    snapshot *snap;
    const fct_desc_params *params;
    pthread_mutex_t mu;
    pthread_cond_t ready, space;
    size_t next;           /* next file to take */
    size_t *done;          /* completion order */
    size_t done_n, popped; /* pushed / popped */
    size_t max_pending;
    int stop;
    int inited; /* mutex and conditions exist */
} shared;

static void run_job(shared *S, job *j)
{
    void *data = NULL;
    size_t size = 0;
    const char *csv_label = j->csv_label;
    if (pipeline_read_file(j->path, &data, &size)) goto fail;
    j->hash = fct_hash64(data, size);
    j->size = (int64_t)size;
    const fct_db_model *e = snapshot_path(S->snap, j->path);
    if (e && e->hash == j->hash) {
        free(data);
        j->id = e->id;
        j->label = csv_label;
        j->act = csv_label && (!e->label || strcmp(e->label, csv_label)) ? ACT_LABEL : ACT_SKIP;
        return;
    }
    if (!e) {
        const fct_db_model *moved = snapshot_claim_moved(S->snap, j->hash);
        if (moved) {
            free(data);
            j->id = moved->id;
            j->label = csv_label;
            j->act = ACT_MOVE;
            return;
        }
    }
    j->label = csv_label ? csv_label : e ? e->label : NULL;
    int st = pipeline_analyse(&j->m, j->path, data, size, S->params, 0, 0);
    if (st) goto fail;
    j->act = ACT_PUT;
    return;
fail:
    j->act = ACT_FAIL;
    j->error = strdup(fct_last_error());
    pipeline_model_release(&j->m);
}

static void *worker(void *arg)
{
    shared *S = arg;
    for (;;) {
        pthread_mutex_lock(&S->mu);
        while (!S->stop && S->next < S->n && S->done_n - S->popped >= S->max_pending)
            pthread_cond_wait(&S->space, &S->mu);
        if (S->stop || S->next >= S->n) {
            pthread_mutex_unlock(&S->mu);
            return NULL;
        }
        size_t i = S->next++;
        pthread_mutex_unlock(&S->mu);
        run_job(S, &S->jobs[i]);
        pthread_mutex_lock(&S->mu);
        S->done[S->done_n++] = i;
        pthread_cond_signal(&S->ready);
        pthread_mutex_unlock(&S->mu);
    }
}

/* Wait up to `timeout` seconds for the next finished job; returns its index
 * or (size_t)-1 on timeout. */
static size_t pop_job(shared *S, double timeout)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    double t = (double)ts.tv_sec + ts.tv_nsec * 1e-9 + timeout;
    ts.tv_sec = (time_t)t;
    ts.tv_nsec = (long)((t - (double)ts.tv_sec) * 1e9);
    size_t r = (size_t)-1;
    pthread_mutex_lock(&S->mu);
    while (S->popped == S->done_n)
        if (pthread_cond_timedwait(&S->ready, &S->mu, &ts) != 0) break;
    if (S->popped < S->done_n) {
        r = S->done[S->popped++];
        pthread_cond_signal(&S->space);
    }
    pthread_mutex_unlock(&S->mu);
    return r;
}

static const char *base_name(const char *path, char *buf, size_t cap)
{
    const char *b = strrchr(path, '/');
    snprintf(buf, cap, "%s", b ? b + 1 : path);
    char *dot = strrchr(buf, '.');
    if (dot && dot != buf) *dot = '\0';
    return buf;
}

/* Write job j inside the open transaction; at most max_poly polygons per
 * level (0: all) go to the polygons table. */
static int write_job(fct_db *db, job *j, uint32_t max_poly)
{
    char name[1024];
    switch (j->act) {
    case ACT_LABEL: return fct_db_set_label(db, j->id, j->label);
    case ACT_MOVE: {
        int st = fct_db_move(db, j->id, j->path, base_name(j->path, name, sizeof name));
        if (!st && j->label) st = fct_db_set_label(db, j->id, j->label);
        return st;
    }
    case ACT_PUT: {
        fct_db_entry e;
        pipeline_entry(&j->m, &e);
        fct_db_level lv[FCT_DESC_MAX_EPS];
        for (uint32_t l = 0; l < e.n_levels; l++) {
            lv[l] = e.levels[l];
            if (max_poly && lv[l].n_polygons > max_poly) lv[l].n_polygons = max_poly;
        }
        e.levels = lv;
        e.model.path = j->path;
        e.model.name = base_name(j->path, name, sizeof name);
        e.model.label = j->label;
        e.model.hash = j->hash;
        e.model.size = j->size;
        e.model.added = (double)time(NULL);
        /* Added or updated is what the write found, not what the snapshot
         * said: another index may have added or removed the path since
         * (its adds were counted as ours). */
        return fct_db_put_ex(db, &e, &j->id, &j->existed);
    }
    default: return 0;
    }
}

/* The closing line.  added + updated + skipped + failed = files; paths
 * and folders that could not be read are counted apart (they used to be
 * counted as failed files: "1 failed (0 files"). */
static void print_summary(const size_t counts[], size_t updated, int unreadable, size_t n_files,
                          double t0, long n_threads)
{
    size_t added = counts[ACT_PUT] - updated;
    updated += counts[ACT_MOVE] + counts[ACT_LABEL];
    printf("%zu added, %zu updated, %zu skipped, %zu failed", added, updated, counts[ACT_SKIP],
           counts[ACT_FAIL]);
    if (unreadable) printf(", %d path%s unreadable", unreadable, unreadable == 1 ? "" : "s");
    printf(" (%zu files, %.2f s, %ld jobs)\n", n_files, fct_time_now() - t0, n_threads);
}

static const char *act_word(const job *j)
{
    switch (j->act) {
    case ACT_PUT: return j->existed ? "updated" : "added";
    case ACT_MOVE: return "moved";
    case ACT_LABEL: return "labelled";
    default: return "skipped";
    }
}

int cmd_index(int argc, char **argv)
{
    static const struct option longopts[] = {{"db", required_argument, NULL, 'd'},
                                             {"labels", required_argument, NULL, 'l'},
                                             {"jobs", required_argument, NULL, 'j'},
                                             {"eps", required_argument, NULL, 'e'},
                                             {"batch", required_argument, NULL, 'b'},
                                             {"verbose", no_argument, NULL, 'v'},
                                             {"max-polygons", required_argument, NULL, 'P'},
                                             {NULL, 0, NULL, 0}};
    const char *db_path = NULL, *labels_path = NULL;
    double eps[FCT_DESC_MAX_EPS];
    int n_eps = 0, verbose = 0, c;
    long jobs = cli_cpu_count(), batch = 16, max_poly = -1;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:l:j:e:b:v", longopts, NULL)) != -1) {
        switch (c) {
        case 'd': db_path = optarg; break;
        case 'l': labels_path = optarg; break;
        case 'j':
            if (cli_parse_long(optarg, 1, 256, &jobs))
                return cli_usage_error("index", "--jobs wants a number from 1 to 256");
            break;
        case 'b':
            if (cli_parse_long(optarg, 1, 100000, &batch))
                return cli_usage_error("index", "--batch wants a positive number");
            break;
        case 'e':
            n_eps = cli_parse_doubles(optarg, eps, FCT_DESC_MAX_EPS);
            if (n_eps < 1)
                return cli_usage_error("index", "--eps wants up to %d numbers like 0.985,0.945",
                                       FCT_DESC_MAX_EPS);
            for (int i = 0; i < n_eps; i++) {
                if (!(eps[i] > 0 && eps[i] <= 1))
                    return cli_usage_error("index", "--eps values must lie in (0, 1]");
                /* A repeat stored every polygonization twice. */
                for (int j = 0; j < i; j++)
                    if (eps[j] == eps[i])
                        return cli_usage_error("index", "--eps gives %g twice: list each "
                                                        "threshold once", eps[i]);
            }
            break;
        case 'v': verbose = 1; break;
        case 'P':
            if (cli_parse_long(optarg, 0, 1000000000, &max_poly))
                return cli_usage_error("index", "--max-polygons wants a number (0 = all)");
            break;
        default: return cli_option_error("index", c, argv);
        }
    }
    if (!db_path) return cli_usage_error("index", "--db is required");
    if (optind >= argc) return cli_usage_error("index", "no folder or file to index");

    int rc = CLI_FAIL, st, walk_errors = 0;
    double t0 = fct_time_now();
    fct_db *db = NULL;
    strvec files = {0};
    labels L = {0};
    snapshot snap = {0};
    shared S;
    memset(&S, 0, sizeof S);
    pthread_t *threads = NULL;
    long n_threads = 0;
    size_t counts[5] = {0}, updated = 0, written = 0, in_batch = 0, *batch_jobs = NULL;
    double batch_t0 = 0;
    int failed_db = 0;

    if (labels_path && labels_load(&L, labels_path)) {
        cli_error_last();
        goto done;
    }
    int paths_failed = 0;
    for (int i = optind; i < argc; i++) {
        struct stat sb;
        if (stat(argv[i], &sb) != 0) {
            cli_error("cannot open '%s': %s", argv[i], strerror(errno));
            walk_errors++;
            paths_failed++;
        } else if (S_ISDIR(sb.st_mode)) {
            if (walk(argv[i], &files, &walk_errors)) paths_failed++;
        } else {
            strvec_push(&files, realpath(argv[i], NULL));
        }
    }
    if (files.n) qsort(files.s, files.n, sizeof *files.s, cmp_strp); /* files.s NULL when 0 */
    size_t u = 0;
    for (size_t i = 0; i < files.n; i++) {
        if (u && !strcmp(files.s[u - 1], files.s[i])) {
            free(files.s[i]);
            continue;
        }
        files.s[u++] = files.s[i];
    }
    files.n = u;
    if (files.n == 0 && paths_failed == argc - optind) {
        /* Nothing found and nothing could be: creating (or opening) the
         * database would only leave an empty file behind a typo. */
        cli_error("nothing to index: database '%s' not opened", db_path);
        print_summary(counts, 0, walk_errors, 0, t0, 0);
        goto done;
    }

    if ((st = fct_db_open(&db, db_path, FCT_DB_CREATE))) {
        cli_error_last();
        goto done;
    }
    fct_desc_params params;
    st = fct_db_params_get(db, &params);
    if (st == FCT_ERR_NOTFOUND) {
        fct_desc_params_default(&params);
        st = 0;
    }
    if (st) {
        cli_error_last();
        goto done;
    }
    if (n_eps) {
        params.n_eps = (uint32_t)n_eps;
        memcpy(params.eps, eps, (size_t)n_eps * sizeof *eps);
    }
    if ((st = fct_db_params_check_set(db, &params)) || (st = snapshot_load(&snap, db))) {
        cli_error_last();
        goto done;
    }
    {
        char buf[32];
        int found = 0;
        if ((st = fct_db_setting_get(db, "max_polygons", buf, sizeof buf, &found))) {
            cli_error_last();
            goto done;
        }
        if (!found) {
            if (max_poly < 0) max_poly = 128;
            snprintf(buf, sizeof buf, "%ld", max_poly);
            if ((st = fct_db_setting_set(db, "max_polygons", buf))) {
                cli_error_last();
                goto done;
            }
        } else if (max_poly >= 0 && max_poly != strtol(buf, NULL, 10)) {
            cli_error("database '%s' stores %s polygons per model and eps; use the same "
                      "--max-polygons, or a new database",
                      db_path, buf);
            goto done;
        } else {
            max_poly = strtol(buf, NULL, 10);
        }
    }

    S.n = files.n;
    S.jobs = calloc(S.n ? S.n : 1, sizeof *S.jobs);
    S.done = calloc(S.n ? S.n : 1, sizeof *S.done);
    S.snap = &snap;
    S.params = &params;
    S.max_pending = (size_t)(4 * jobs + 4);
    pthread_mutex_init(&S.mu, NULL);
    pthread_cond_init(&S.ready, NULL);
    pthread_cond_init(&S.space, NULL);
    S.inited = 1;
    if (!S.jobs || !S.done) {
        cli_error("out of memory");
        goto done;
    }
    for (size_t i = 0; i < S.n; i++) S.jobs[i].path = files.s[i];
    if (labels_path) {
        /* Classes are looked up here, once, so the workers need no lock and
         * what the file did not cover can be said. */
        size_t unlabelled = 0, first_unlabelled = 0, unused = 0;
        const label_row *first_unused = NULL;
        for (size_t i = 0; i < S.n; i++) {
            label_row *r = labels_find(&L, S.jobs[i].path);
            if (r) {
                r->used = 1;
                S.jobs[i].csv_label = r->label;
            } else if (!unlabelled++) {
                first_unlabelled = i;
            }
        }
        labels_share_use(&L, 1);
        labels_share_use(&L, 0);
        for (size_t i = 0; i < L.n; i++)
            if (!L.r[i].used && !unused++) first_unused = &L.r[i];
        if (L.n_extra)
            cli_error("warning: '%s': columns after the class are ignored (line %zu%s)",
                      labels_path, L.extra_line, L.n_extra > 1 ? " and others" : "");
        if (unlabelled)
            cli_error("warning: %zu of %zu files have no class in '%s' (first: %s)", unlabelled,
                      S.n, labels_path, S.jobs[first_unlabelled].path);
        if (unused)
            cli_error("warning: %zu row%s of '%s' name%s no file being indexed (first: line %zu, "
                      "'%s')",
                      unused, unused == 1 ? "" : "s", labels_path, unused == 1 ? "s" : "",
                      first_unused->line, first_unused->field);
    }
    if (jobs > (long)S.n) jobs = S.n ? (long)S.n : 1;
    threads = calloc(jobs > 0 ? (size_t)jobs : 1u, sizeof *threads);
    for (long i = 0; threads && i < jobs; i++)
        if (pthread_create(&threads[i], NULL, worker, &S) == 0) n_threads++;
    if (n_threads == 0 && S.n) {
        cli_error("cannot start analysis threads");
        goto stop;
    }

    /* The single writer: batches of `batch` models or one second. */
    batch_jobs = calloc((size_t)batch + 1, sizeof *batch_jobs);
    while (written < S.n && !failed_db) {
        size_t i = pop_job(&S, in_batch ? 0.2 : 1.0);
        if (i != (size_t)-1) {
            job *j = &S.jobs[i];
            written++;
            if (j->act == ACT_FAIL) {
                cli_error("%s", j->error ? j->error : "unknown error");
                counts[ACT_FAIL]++;
            } else if (j->act == ACT_SKIP) {
                counts[ACT_SKIP]++;
            } else {
                if (!in_batch) {
                    if ((st = fct_db_begin(db))) {
                        cli_error_last();
                        failed_db = 1;
                        break;
                    }
                    batch_t0 = fct_time_now();
                }
                if ((st = write_job(db, j, (uint32_t)max_poly))) {
                    if (st == FCT_ERR_BUSY || st == FCT_ERR_DB || st == FCT_ERR_IO) {
                        cli_error_last();
                        failed_db = 1;
                        break;
                    }
                    /* The model vanished or its path was taken meanwhile
                     * (another index): report it and go on. */
                    cli_error("%s: %s", j->path, fct_last_error());
                    j->act = ACT_FAIL;
                    counts[ACT_FAIL]++;
                } else {
                    batch_jobs[in_batch++] = i;
                }
            }
            pipeline_model_release(&j->m);
            cli_progress("index", written, S.n);
        }
        if (in_batch && (in_batch >= (size_t)batch || written == S.n ||
                         fct_time_now() - batch_t0 >= 1.0)) {
            if ((st = fct_db_commit(db))) {
                cli_error_last();
                failed_db = 1;
                break;
            }
            for (size_t b = 0; b < in_batch; b++) {
                job *j = &S.jobs[batch_jobs[b]];
                counts[j->act]++;
                if (j->act == ACT_PUT && j->existed) updated++;
                char q[8192];
                if (verbose) printf("%s %s\n", act_word(j), cli_quoted(q, sizeof q, j->path));
            }
            if (verbose) fflush(stdout);
            in_batch = 0;
        }
    }
    if (failed_db) fct_db_rollback(db);
stop:
    pthread_mutex_lock(&S.mu);
    S.stop = 1;
    pthread_cond_broadcast(&S.space);
    pthread_mutex_unlock(&S.mu);
    for (long i = 0; i < n_threads; i++) pthread_join(threads[i], NULL);
    for (size_t i = 0; i < S.n; i++) {
        pipeline_model_release(&S.jobs[i].m);
        free(S.jobs[i].error);
    }
    if (failed_db || (n_threads == 0 && S.n)) goto done;

    /* Refresh the index files now, so queries find them current. */
    fct_desc_kind kinds[PIPELINE_MAX_KINDS];
    uint32_t nk = pipeline_kinds(kinds, PIPELINE_MAX_KINDS);
    for (uint32_t k = 0; k < nk; k++) {
        fct_db_index *ix = NULL;
        char notice[4600];
        if (fct_db_index_open(&ix, db, kinds[k], NULL, notice, sizeof notice))
            cli_error("cannot build the '%s' index: %s", fct_desc_kind_name(kinds[k]),
                      fct_last_error());
        else if (strstr(notice, "rebuilt in memory")) /* the save failed (a full disk) */
            cli_error("warning: %s: queries will rebuild it", notice);
        fct_db_index_free(ix);
    }
    print_summary(counts, updated, walk_errors, S.n, t0, n_threads);
    rc = counts[ACT_FAIL] || walk_errors ? CLI_FAIL : CLI_OK;
done:
    if (S.inited) {
        pthread_mutex_destroy(&S.mu);
        pthread_cond_destroy(&S.ready);
        pthread_cond_destroy(&S.space);
    }
    free(batch_jobs);
    free(threads);
    free(S.jobs);
    free(S.done);
    snapshot_free(&snap);
    labels_free(&L);
    strvec_free(&files);
    fct_db_close(db);
    return rc;
}
