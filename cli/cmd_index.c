/* facetdb index: add a collection of model files to a shape database.
 *
 * Worker threads read, hash and analyse files; the main thread is the one
 * writer to SQLite and commits a batch every 16 models or every second, so a
 * crash loses at most the open batch and never half a model.  Files are
 * identified by content hash (XXH64): unchanged ones are skipped, changed
 * ones re-indexed under the same id, moved ones (same hash, the old path
 * gone) get their new path without being analysed again. */
#include "cli.h"
#include "facet_pipeline.h"
#include "index.h"

#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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

/* ---- jobs ---------------------------------------------------------------- */

typedef enum action { ACT_SKIP, ACT_LABEL, ACT_MOVE, ACT_PUT, ACT_FAIL } action;

typedef struct job {
    const char *path;
    action act;
    int existed; /* the path was in the database when written (update, not add) */
    int64_t id;  /* ACT_MOVE / ACT_LABEL: the stored model */
    uint64_t hash;
    int64_t size;
    const char *label;     /* borrowed from the labels or the snapshot */
    const char *csv_label; /* the labels file's class for it, or NULL */
    char *error;
    fct_pipeline_model m;
} job;

/* What the analysis threads share: read-only while they run. */
typedef struct shared {
    job *jobs;
    size_t n;
    snapshot *snap;
    const fct_desc_params *params;
} shared;

/* Read, hash and (unless skipped or moved) analyse file j: the work of one
 * pool item, on an analysis thread. */
static void run_job(void *ctx, size_t item)
{
    shared *S = ctx;
    job *j = &S->jobs[item];
    void *data = NULL;
    size_t size = 0;
    const char *csv_label = j->csv_label;
    if (fct_file_read(&data, &size, j->path)) goto fail;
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
    int st = fct_pipeline_analyse(&j->m, j->path, data, size, S->params, 0, 0);
    if (st) goto fail;
    j->act = ACT_PUT;
    return;
fail:
    j->act = ACT_FAIL;
    j->error = strdup(fct_last_error());
    fct_pipeline_release(&j->m);
}

/* Write job j inside the open transaction; at most max_poly polygons per
 * level (0: all) go to the polygons table. */
static int write_job(fct_db *db, job *j, uint32_t max_poly)
{
    char name[1024];
    switch (j->act) {
    case ACT_LABEL: return fct_db_set_label(db, j->id, j->label);
    case ACT_MOVE: {
        int st = fct_db_move(db, j->id, j->path, cli_base_name(name, sizeof name, j->path));
        if (!st && j->label) st = fct_db_set_label(db, j->id, j->label);
        return st;
    }
    case ACT_PUT: {
        fct_db_entry e;
        fct_pipeline_entry(&e, &j->m);
        fct_db_level lv[FCT_DESC_MAX_EPS];
        for (uint32_t l = 0; l < e.n_levels; l++) {
            lv[l] = e.levels[l];
            if (max_poly && lv[l].n_polygons > max_poly) lv[l].n_polygons = max_poly;
        }
        e.levels = lv;
        e.model.path = j->path;
        e.model.name = cli_base_name(name, sizeof name, j->path);
        e.model.label = j->label;
        e.model.hash = j->hash;
        e.model.size = j->size;
        e.model.added = (double)time(NULL);
        /* Added or updated is what the write found, not what the snapshot
         * said: another index may have added or removed the path since
         * (its adds were counted as ours). */
        return fct_db_put(&j->id, &j->existed, db, &e);
    }
    default: return 0;
    }
}

/* The closing line.  added + updated + skipped + failed = files; paths
 * and folders that could not be read are counted apart: they are not
 * files. */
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

/* ---- the command ---------------------------------------------------------- */

typedef struct index_args {
    const char *db_path, *labels_path;
    double eps[FCT_DESC_MAX_EPS];
    int n_eps, verbose;
    long jobs, batch, max_poly; /* max_poly -1: not given */
    char *const *paths;         /* the folders and files to index */
    int n_paths;
} index_args;

/* Everything one run holds; index_free releases it. */
typedef struct index_run {
    const index_args *a;
    double t0;
    fct_db *db;
    strvec files;
    labels L;
    snapshot snap;
    fct_desc_params params;
    shared S;
    long max_poly; /* polygons stored per model and eps (0: all) */
    fct_pool *pool;
    unsigned n_threads;
    int walk_errors;
    size_t counts[5], updated; /* jobs committed, by action; updates among the puts */
} index_run;

static int parse_args(index_args *a, int argc, char **argv)
{
    static const struct option longopts[] = {
        {"db", required_argument, NULL, 'd'},           {"labels", required_argument, NULL, 'l'},
        {"jobs", required_argument, NULL, 'j'},         {"eps", required_argument, NULL, 'e'},
        {"batch", required_argument, NULL, 'b'},        {"verbose", no_argument, NULL, 'v'},
        {"max-polygons", required_argument, NULL, 'P'}, {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    a->jobs = cli_cpu_count();
    a->batch = 16;
    a->max_poly = -1;
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:l:j:e:b:v", longopts, NULL)) != -1) {
        switch (c) {
        case 'd': a->db_path = optarg; break;
        case 'l': a->labels_path = optarg; break;
        case 'j':
            if (cli_parse_long(optarg, 1, 256, &a->jobs))
                return cli_usage_error("index", "--jobs wants a number from 1 to 256");
            break;
        case 'b':
            if (cli_parse_long(optarg, 1, 100000, &a->batch))
                return cli_usage_error("index", "--batch wants a positive number");
            break;
        case 'e': {
            int rc = cli_parse_eps(a->eps, &a->n_eps, FCT_DESC_MAX_EPS, optarg, CLI_EPS_INDEX);
            if (rc != CLI_OK) return rc;
            break;
        }
        case 'v': a->verbose = 1; break;
        case 'P':
            if (cli_parse_long(optarg, 0, 1000000000, &a->max_poly))
                return cli_usage_error("index", "--max-polygons wants a number (0 = all)");
            break;
        default: return cli_option_error("index", c, argv);
        }
    }
    if (!a->db_path) return cli_usage_error("index", "--db is required");
    if (optind >= argc) return cli_usage_error("index", "no folder or file to index");
    a->paths = argv + optind;
    a->n_paths = argc - optind;
    return CLI_OK;
}

/* The database, its descriptor parameters (the stored ones, else the
 * defaults with --eps), the snapshot, and the polygons stored per model
 * (fixed by the first index, like the parameters). */
static int open_db(index_run *r)
{
    const index_args *a = r->a;
    int st = fct_db_open(&r->db, a->db_path, FCT_DB_CREATE);
    if (!st) st = fct_db_params_get(&r->params, r->db);
    if (st == FCT_ERR_NOTFOUND) {
        fct_desc_params_default(&r->params);
        st = 0;
    }
    if (st) return cli_error_last();
    if (a->n_eps) {
        r->params.n_eps = (uint32_t)a->n_eps;
        memcpy(r->params.eps, a->eps, (size_t)a->n_eps * sizeof *a->eps);
    }
    if (fct_db_params_check_set(r->db, &r->params) || snapshot_load(&r->snap, r->db))
        return cli_error_last();
    char buf[32];
    int found = 0;
    if (fct_db_setting_get(buf, sizeof buf, &found, r->db, "max_polygons")) return cli_error_last();
    long *max_poly = &r->max_poly;
    *max_poly = a->max_poly;
    if (!found) {
        if (*max_poly < 0) *max_poly = 128;
        snprintf(buf, sizeof buf, "%ld", *max_poly);
        if (fct_db_setting_set(r->db, "max_polygons", buf)) return cli_error_last();
    } else if (*max_poly >= 0 && *max_poly != strtol(buf, NULL, 10)) {
        return cli_error("database '%s' stores %s polygons per model and eps; use the same "
                         "--max-polygons, or a new database",
                         a->db_path, buf);
    } else {
        *max_poly = strtol(buf, NULL, 10);
    }
    return CLI_OK;
}

/* Give each job its class from the labels file, once, so the workers need
 * no lock, and say what the file did not cover. */
static void assign_labels(index_run *r)
{
    const char *csv = r->a->labels_path;
    shared *S = &r->S;
    labels *L = &r->L;
    size_t unlabelled = 0, first_unlabelled = 0, unused = 0;
    const label_row *first_unused = NULL;
    for (size_t i = 0; i < S->n; i++) {
        label_row *row = labels_find(L, S->jobs[i].path);
        if (row) {
            row->used = 1;
            S->jobs[i].csv_label = row->label;
        } else if (!unlabelled++) {
            first_unlabelled = i;
        }
    }
    labels_share_use(L);
    for (size_t i = 0; i < L->n; i++)
        if (!L->r[i].used && !unused++) first_unused = &L->r[i];
    if (L->n_extra)
        cli_error("warning: '%s': columns after the class are ignored (line %zu%s)", csv,
                  L->extra_line, L->n_extra > 1 ? " and others" : "");
    if (unlabelled)
        cli_error("warning: %zu of %zu files have no class in '%s' (first: %s)", unlabelled, S->n,
                  csv, S->jobs[first_unlabelled].path);
    if (unused)
        cli_error("warning: %zu row%s of '%s' name%s no file being indexed (first: line %zu, "
                  "'%s')",
                  unused, unused == 1 ? "" : "s", csv, unused == 1 ? "s" : "", first_unused->line,
                  first_unused->field);
}

/* One job per file, classes assigned, and the analysis threads started. */
static int start_jobs(index_run *r)
{
    shared *S = &r->S;
    S->n = r->files.n;
    S->jobs = calloc(S->n ? S->n : 1, sizeof *S->jobs);
    S->snap = &r->snap;
    S->params = &r->params;
    if (!S->jobs) return cli_error("out of memory");
    for (size_t i = 0; i < S->n; i++) S->jobs[i].path = r->files.s[i];
    if (r->a->labels_path) assign_labels(r);
    long jobs = r->a->jobs;
    if (jobs > (long)S->n) jobs = S->n ? (long)S->n : 1;
    if (fct_pool_new(&r->pool, S->n, (unsigned)jobs, (size_t)(4 * jobs + 4), run_job, S))
        return cli_error("out of memory");
    r->n_threads = fct_pool_threads(r->pool);
    if (r->n_threads == 0 && S->n) return cli_error("cannot start analysis threads");
    return CLI_OK;
}

/* Count the batch's jobs once it is committed and, with --verbose, say
 * what became of each. */
static void batch_committed(index_run *r, const size_t *batch_jobs, size_t n)
{
    for (size_t b = 0; b < n; b++) {
        job *j = &r->S.jobs[batch_jobs[b]];
        r->counts[j->act]++;
        if (j->act == ACT_PUT && j->existed) r->updated++;
        char q[8192];
        if (r->a->verbose) printf("%s %s\n", act_word(j), cli_quoted(q, sizeof q, j->path));
    }
    if (r->a->verbose) fflush(stdout);
}

/* The single writer: take finished jobs in the order they finish and
 * commit them in batches of --batch models or one second, so a crash loses
 * at most the open batch.  Returns -1 when the database failed (the open
 * batch is then rolled back), else 0. */
static int write_jobs(index_run *r)
{
    shared *S = &r->S;
    size_t written = 0, in_batch = 0;
    size_t *batch_jobs = calloc((size_t)r->a->batch + 1, sizeof *batch_jobs);
    double batch_t0 = 0;
    int failed_db = 0, st;
    while (written < S->n && !failed_db) {
        size_t i = fct_pool_pop(r->pool, in_batch ? 0.2 : 1.0);
        if (i != FCT_POOL_NONE) {
            job *j = &S->jobs[i];
            written++;
            if (j->act == ACT_FAIL) {
                cli_error("%s", j->error ? j->error : "unknown error");
                r->counts[ACT_FAIL]++;
            } else if (j->act == ACT_SKIP) {
                r->counts[ACT_SKIP]++;
            } else {
                if (!in_batch) {
                    if ((st = fct_db_begin(r->db))) {
                        cli_error_last();
                        failed_db = 1;
                        break;
                    }
                    batch_t0 = fct_time_now();
                }
                if ((st = write_job(r->db, j, (uint32_t)r->max_poly))) {
                    if (st == FCT_ERR_BUSY || st == FCT_ERR_DB || st == FCT_ERR_IO) {
                        cli_error_last();
                        failed_db = 1;
                        break;
                    }
                    /* The model vanished or its path was taken meanwhile
                     * (another index): report it and go on. */
                    cli_error("%s: %s", j->path, fct_last_error());
                    j->act = ACT_FAIL;
                    r->counts[ACT_FAIL]++;
                } else {
                    batch_jobs[in_batch++] = i;
                }
            }
            fct_pipeline_release(&j->m);
            cli_progress("index", written, S->n);
        }
        if (in_batch && (in_batch >= (size_t)r->a->batch || written == S->n ||
                         fct_time_now() - batch_t0 >= 1.0)) {
            if ((st = fct_db_commit(r->db))) {
                cli_error_last();
                failed_db = 1;
                break;
            }
            batch_committed(r, batch_jobs, in_batch);
            in_batch = 0;
        }
    }
    if (failed_db) fct_db_rollback(r->db);
    free(batch_jobs);
    return failed_db ? -1 : 0;
}

/* Stop the analysis threads and release what the jobs still hold. */
static void stop_jobs(index_run *r)
{
    fct_pool_free(r->pool);
    r->pool = NULL;
    for (size_t i = 0; i < r->S.n; i++) {
        fct_pipeline_release(&r->S.jobs[i].m);
        free(r->S.jobs[i].error);
        r->S.jobs[i].error = NULL;
    }
}

/* Rebuild the index files now, so that queries find them current. */
static void refresh_indexes(fct_db *db)
{
    fct_desc_kind kinds[FCT_PIPELINE_MAX_KINDS];
    uint32_t nk = fct_pipeline_kinds(kinds, FCT_PIPELINE_MAX_KINDS);
    for (uint32_t k = 0; k < nk; k++) {
        fct_db_index *ix = NULL;
        char notice[4600];
        if (fct_db_index_open(&ix, notice, sizeof notice, db, kinds[k], NULL))
            cli_error("cannot build the '%s' index: %s", fct_desc_kind_name(kinds[k]),
                      fct_last_error());
        else if (strstr(notice, "rebuilt in memory")) /* the save failed (a full disk) */
            cli_error("warning: %s: queries will rebuild it", notice);
        fct_db_index_free(ix);
    }
}

static void index_free(index_run *r)
{
    fct_pool_free(r->pool);
    free(r->S.jobs);
    snapshot_free(&r->snap);
    labels_free(&r->L);
    strvec_free(&r->files);
    fct_db_free(r->db);
}

int cmd_index(int argc, char **argv)
{
    index_args a;
    int rc = parse_args(&a, argc, argv);
    if (rc != CLI_OK) return rc;
    index_run r;
    memset(&r, 0, sizeof r);
    r.a = &a;
    r.t0 = fct_time_now();
    rc = CLI_FAIL;
    if (a.labels_path && labels_load(&r.L, a.labels_path)) {
        cli_error_last();
        goto done;
    }
    int n_failed = 0;
    index_collect_files(&r.files, &r.walk_errors, &n_failed, a.paths, a.n_paths);
    if (r.files.n == 0 && n_failed == a.n_paths) {
        /* Nothing found and nothing could be: creating (or opening) the
         * database would only leave an empty file behind a typo. */
        cli_error("nothing to index: database '%s' not opened", a.db_path);
        print_summary(r.counts, 0, r.walk_errors, 0, r.t0, 0);
        goto done;
    }
    if (open_db(&r) != CLI_OK) goto done;
    int started = start_jobs(&r) == CLI_OK;
    int failed_db = started ? write_jobs(&r) : 0;
    stop_jobs(&r);
    if (!started || failed_db) goto done;
    refresh_indexes(r.db);
    print_summary(r.counts, r.updated, r.walk_errors, r.S.n, r.t0, r.n_threads);
    rc = r.counts[ACT_FAIL] || r.walk_errors ? CLI_FAIL : CLI_OK;
done:
    index_free(&r);
    return rc;
}
