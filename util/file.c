/* Whole files into memory (fct_file_read). */
#include "facet_util.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int fct_file_read(void **data, size_t *size, const char *path)
{
    *data = NULL;
    *size = 0;
    int is_stdin = !strcmp(path, "-");
    FILE *fp = is_stdin ? stdin : fopen(path, "rb");
    if (!fp) return fct_error_set(FCT_ERR_IO, "cannot open '%s': %s", path, strerror(errno));
    struct stat sb;
    if (!is_stdin && fstat(fileno(fp), &sb) == 0 &&
        (S_ISCHR(sb.st_mode) || S_ISBLK(sb.st_mode) || S_ISSOCK(sb.st_mode))) {
        fclose(fp); /* /dev/zero would be read until memory runs out */
        return fct_error_set(FCT_ERR_IO, "cannot read '%s': is a device, not a file", path);
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    int st = 0;
    if (!buf) {
        st = fct_error_set(FCT_ERR_NOMEM, "out of memory reading '%s'", path);
        goto done;
    }
    for (;;) {
        if (n == cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                st = fct_error_set(FCT_ERR_NOMEM, "out of memory reading '%s'", path);
                goto done;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n, fp);
        n += got;
        if (got == 0) break;
    }
    if (ferror(fp)) st = fct_error_set(FCT_ERR_IO, "cannot read '%s': %s", path, strerror(errno));
done:
    if (!is_stdin) fclose(fp);
    if (st) {
        free(buf);
        return st;
    }
    *data = buf;
    *size = n;
    return 0;
}
