/* facetdb index: the classes of a labels CSV ('file,class' rows) and the
 * lookup of a file's class (index.h). */
#include "cli.h"
#include "index.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>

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

int labels_load(labels *L, const char *csv)
{
    void *data;
    size_t size;
    memset(L, 0, sizeof *L);
    int st = fct_file_read(&data, &size, csv);
    if (st) return st;
    char *dir = strdup(csv);
    char *slash = dir ? strrchr(dir, '/') : NULL;
    if (slash) *slash = '\0';
    fct_csv c;
    fct_csv_init(&c, data, size);
    size_t cap = 0, line = 0;
    while (fct_csv_more(&c) && !st) {
        int eol = 0;
        line++;
        char *file = fct_csv_field(&eol, &c);
        char *label = eol ? NULL : fct_csv_field(&eol, &c);
        if (!eol) {
            if (!L->n_extra++) L->extra_line = line;
            while (!eol) free(fct_csv_field(&eol, &c));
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
label_row *labels_find(const labels *L, const char *abs)
{
    label_row *r = labels_search(L, L->by_abs, L->n_abs, abs, 1);
    if (r) return r;
    const char *b = strrchr(abs, '/');
    return labels_search(L, L->by_base, L->n_base, b ? b + 1 : abs, 0);
}

/* A row that repeats a used one (same file, same class) is used too. */
static void share_use(labels *L, int by_abs)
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

void labels_share_use(labels *L)
{
    share_use(L, 1);
    share_use(L, 0);
}

void labels_free(labels *L)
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
