/* facetdb remove: delete models (by id or path) from a shape database. */
#include "cli.h"
#include "facet_pipeline.h"

#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char cmd_remove_usage[] =
    "usage: facetdb remove --db DB ID|PATH...\n"
    "\n"
    "Delete the models with these ids or paths, with their polygons and vectors,\n"
    "in one transaction: when one of them names no model, nothing is removed\n"
    "(exit 1).  A model named twice (by id or path) is removed once.  An argument\n"
    "that names an existing file, or is not a number, is taken as a path.\n";

/* The id of the model `arg` names (0 when none, with the message written);
 * a negative status when the database fails. */
static int resolve(fct_db *db, const char *db_path, const char *arg, int64_t *id)
{
    long n = 0;
    struct stat sb;
    int by_path = stat(arg, &sb) == 0 || cli_parse_long(arg, 1, 0x7fffffffffffffffL, &n);
    char *abs = by_path ? cli_stored_path(arg) : NULL;
    fct_db_models *m = NULL;
    fct_db_filter f = {by_path ? 0 : n, by_path ? (abs ? abs : arg) : NULL, 0, 0};
    int st = fct_db_models_new(&m, db, &f);
    free(abs);
    *id = !st && m->n ? m->items[0].id : 0;
    fct_db_models_free(m);
    if (st) return st;
    if (*id) return 0;
    if (by_path) cli_error("database '%s' holds no model with path '%s'", db_path, arg);
    else cli_error("database '%s' has no model %ld", db_path, n);
    return 0;
}

int cmd_remove(int argc, char **argv)
{
    static const struct option longopts[] = {{"db", required_argument, NULL, 'd'},
                                             {NULL, 0, NULL, 0}};
    const char *db_path = NULL;
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":d:", longopts, NULL)) != -1) {
        if (c == 'd') db_path = optarg;
        else return cli_option_error("remove", c, argv);
    }
    if (!db_path) return cli_usage_error("remove", "--db is required");
    if (optind >= argc) return cli_usage_error("remove", "give ids or paths to remove");
    fct_db *db = NULL;
    int64_t *ids = NULL;
    int rc = CLI_FAIL, n = 0, missing = 0;
    if (cli_open_db(&db, db_path, 0)) return CLI_FAIL;
    /* Every argument is looked up under the write lock before anything is
     * removed, so one that names no model removes nothing, and a repeated
     * one is removed once. */
    if (fct_db_begin(db)) {
        cli_error_last();
        goto done;
    }
    ids = malloc((size_t)(argc - optind) * sizeof *ids);
    if (!ids) {
        cli_error("out of memory");
        goto done;
    }
    for (int i = optind; i < argc; i++) {
        int64_t id;
        if (resolve(db, db_path, argv[i], &id)) {
            cli_error_last();
            goto done;
        }
        int seen = !id;
        for (int j = 0; j < n && !seen; j++) seen = ids[j] == id;
        if (!id) missing++;
        else if (!seen) ids[n++] = id;
    }
    if (missing) {
        cli_error("nothing removed: %d of %d argument%s name%s no model", missing, argc - optind,
                  argc - optind == 1 ? "" : "s", argc - optind == 1 ? "s" : "");
        goto done;
    }
    for (int i = 0; i < n; i++)
        if (fct_db_remove(db, ids[i])) {
            cli_error_last();
            goto done;
        }
    if (fct_db_commit(db)) {
        cli_error_last();
        goto done;
    }
    for (int i = 0; i < n; i++) printf("removed model %lld\n", (long long)ids[i]);
    printf("%d model%s removed\n", n, n == 1 ? "" : "s");
    rc = CLI_OK;
done:
    free(ids);
    fct_db_free(db); /* rolls back what was not committed */
    return rc;
}
