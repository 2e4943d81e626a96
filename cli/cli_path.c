/* Paths as the commands show and store them (cli.h). */
#include "cli.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *cli_file_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

const char *cli_base_name(char *buf, size_t cap, const char *path)
{
    snprintf(buf, cap, "%s", cli_file_name(path));
    char *dot = strrchr(buf, '.');
    if (dot && dot != buf) *dot = '\0';
    return buf;
}

char *cli_stored_path(const char *arg)
{
    char *abs = realpath(arg, NULL);
    if (abs) return abs;
    const char *slash = strrchr(arg, '/');
    char *dir = slash ? strndup(arg, (size_t)(slash - arg) + (slash == arg)) : strdup(".");
    char *rdir = dir ? realpath(dir, NULL) : NULL;
    const char *base = slash ? slash + 1 : arg;
    char *out = NULL;
    if (rdir && (out = malloc(strlen(rdir) + strlen(base) + 2)))
        sprintf(out, "%s%s%s", rdir, strcmp(rdir, "/") ? "/" : "", base);
    free(dir);
    free(rdir);
    return out ? out : strdup(arg);
}
