/* CSV fields (RFC 4180), one at a time (fct_csv_field). */
#include "facet_util.h"

#include <stdlib.h>

char *fct_csv_field(int *eol, fct_csv *c)
{
    const char *s = c->p, *end = c->end;
    size_t cap = 64, n = 0;
    char *out = malloc(cap);
    if (!out) return NULL;
    int quoted = s < end && *s == '"';
    if (quoted) s++;
    while (s < end) {
        char ch = *s;
        if (quoted) {
            if (ch == '"') {
                if (s + 1 < end && s[1] == '"') {
                    s++;
                } else {
                    quoted = 0;
                    s++;
                    continue;
                }
            }
        } else if (ch == ',' || ch == '\n' || ch == '\r') {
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
        out[n++] = ch;
        s++;
    }
    out[n] = '\0';
    *eol = s >= end || *s != ',';
    if (s < end && *s == ',') {
        s++;
    } else {
        if (s < end && *s == '\r') s++;
        if (s < end && *s == '\n') s++;
    }
    c->p = s;
    return out;
}
