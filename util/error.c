/* The per-thread error message, status names and the debug assertion
 * handler. */
#include "facet_util.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One message per thread so that models can be processed on all cores and
 * each failure still reports its own file and line. */
static _Thread_local char fct_msg[1024];

const char *fct_last_error(void) { return fct_msg; }

int fct_error_set(int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(fct_msg, sizeof fct_msg, fmt, ap);
    va_end(ap);
    return status;
}

int fct_error_prefix(int status, const char *prefix)
{
    if (!prefix || !*prefix) return status; /* nothing to add */
    char tmp[sizeof fct_msg];
    size_t n = strlen(prefix);
    if (n > sizeof tmp - 3) n = sizeof tmp - 3;
    memcpy(tmp, prefix, n);
    tmp[n] = ':';
    tmp[n + 1] = ' ';
    size_t rest = strlen(fct_msg);
    if (rest > sizeof tmp - n - 3) rest = sizeof tmp - n - 3;
    memcpy(tmp + n + 2, fct_msg, rest);
    tmp[n + 2 + rest] = '\0';
    memcpy(fct_msg, tmp, sizeof fct_msg);
    return status;
}

void fct_error_clear(void) { fct_msg[0] = '\0'; }

const char *fct_status_name(int status)
{
    switch (status) {
    case FCT_OK: return "ok";
    case FCT_ERR_NOMEM: return "out of memory";
    case FCT_ERR_IO: return "i/o error";
    case FCT_ERR_PARSE: return "parse error";
    case FCT_ERR_INVALID: return "invalid input";
    case FCT_ERR_LIMIT: return "limit exceeded";
    case FCT_ERR_UNSUPPORTED: return "unsupported";
    case FCT_ERR_EMPTY: return "no faces";
    case FCT_ERR_DB: return "database error";
    case FCT_ERR_INDEX: return "index error";
    case FCT_ERR_NOTFOUND: return "not found";
    case FCT_ERR_BUSY: return "busy";
    case FCT_ERR_VERSION: return "version mismatch";
    case FCT_ERR_MISMATCH: return "parameter mismatch";
    default: return "unknown error";
    }
}

void fct_assert_fail(const char *expr, const char *file, int line)
{
    fprintf(stderr, "facetdb: %s:%d: assertion '%s' failed\n", file, line, expr);
    abort();
}
