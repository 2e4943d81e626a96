/* facetdb index: the list of files to index, from the folders and files
 * named (index.h). */
#include "cli.h"
#include "index.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int strvec_push(strvec *v, char *s)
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

void strvec_free(strvec *v)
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

void index_collect_files(strvec *files, int *n_errors, int *n_failed, char *const *paths, int n)
{
    for (int i = 0; i < n; i++) {
        struct stat sb;
        if (stat(paths[i], &sb) != 0) {
            cli_error("cannot open '%s': %s", paths[i], strerror(errno));
            (*n_errors)++;
            (*n_failed)++;
        } else if (S_ISDIR(sb.st_mode)) {
            if (walk(paths[i], files, n_errors)) (*n_failed)++;
        } else {
            strvec_push(files, realpath(paths[i], NULL));
        }
    }
    if (files->n) qsort(files->s, files->n, sizeof *files->s, cmp_strp); /* s NULL when 0 */
    size_t u = 0;
    for (size_t i = 0; i < files->n; i++) {
        if (u && !strcmp(files->s[u - 1], files->s[i])) {
            free(files->s[i]);
            continue;
        }
        files->s[u++] = files->s[i];
    }
    files->n = u;
}
