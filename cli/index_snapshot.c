/* facetdb index: the models the database held when the run began, looked
 * up by path and by content hash (index.h). */
#include "index.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

int snapshot_load(snapshot *s, fct_db *db)
{
    memset(s, 0, sizeof *s);
    int st = fct_db_models_new(&s->m, db, NULL);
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

const fct_db_model *snapshot_path(const snapshot *s, const char *path)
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

const fct_db_model *snapshot_claim_moved(snapshot *s, uint64_t hash)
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

void snapshot_free(snapshot *s)
{
    fct_db_models_free(s->m);
    free(s->by_path);
    free(s->by_hash);
    free(s->claimed);
}
