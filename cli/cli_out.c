/* Output shared by the commands: messages, quoting for tables, JSON and
 * CSV values, threshold labels and the progress bar (cli.h). */
#include "cli.h"
#include "facet_util.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cli_error(const char *fmt, ...)
{
    va_list ap;
    fputs("facetdb: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return CLI_FAIL;
}

int cli_error_last(void)
{
    const char *m = fct_last_error();
    return cli_error("%s", m && *m ? m : "unknown error");
}

void cli_eps_text(char *buf, size_t cap, double eps)
{
    for (int prec = 3; prec <= 17; prec++) {
        snprintf(buf, cap, "%.*f", prec, eps);
        if (strtod(buf, NULL) == eps) return;
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, cap, "%.*g", prec, eps);
        if (strtod(buf, NULL) == eps) return;
    }
}

const char *cli_quoted(char *buf, size_t cap, const char *s)
{
    if (!s) return "-";
    const unsigned char *p = (const unsigned char *)s;
    int plain = 1;
    for (; *p && plain; p++) plain = *p >= 0x20 && *p != 0x7f && *p != '"' && *p != '\\';
    if (plain || cap < 3) return s;
    size_t n = 0;
    buf[n++] = '"';
    for (p = (const unsigned char *)s; *p && n + 6 < cap; p++) {
        const char *esc = *p == '\n'   ? "\\n"
                          : *p == '\t' ? "\\t"
                          : *p == '"'  ? "\\\""
                          : *p == '\\' ? "\\\\"
                                       : NULL;
        if (esc) n += (size_t)snprintf(buf + n, cap - n, "%s", esc);
        else if (*p < 0x20 || *p == 0x7f) n += (size_t)snprintf(buf + n, cap - n, "\\%03o", *p);
        else buf[n++] = (char)*p;
    }
    buf[n++] = '"';
    buf[n] = '\0';
    return buf;
}

/* Length of the well-formed UTF-8 sequence at p (1-4), or 0 when it is not
 * one (a stray continuation byte, an overlong form, a surrogate, beyond
 * U+10FFFF, or cut short). */
static int utf8_len(const unsigned char *p)
{
    unsigned c = p[0];
    int n = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 0;
    if (!n || c > 0xF4 || c == 0xC0 || c == 0xC1) return 0;
    uint32_t cp = c & (0x7Fu >> n);
    for (int i = 1; i < n; i++) {
        if ((p[i] & 0xC0) != 0x80) return 0; /* also stops at the NUL */
        cp = cp << 6 | (p[i] & 0x3Fu);
    }
    static const uint32_t min[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
    return n;
}

void cli_json_string(FILE *fp, const char *s)
{
    if (!s) {
        fputs("null", fp);
        return;
    }
    fputc('"', fp);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p >= 0x80) {
            /* JSON is Unicode: a byte that is not UTF-8 (a Latin-1 file
             * name) becomes U+FFFD rather than invalid output. */
            int n = utf8_len(p);
            if (!n) {
                fputs("\\ufffd", fp);
                continue;
            }
            fwrite(p, 1, (size_t)n, fp);
            p += n - 1;
            continue;
        }
        switch (*p) {
        case '"': fputs("\\\"", fp); break;
        case '\\': fputs("\\\\", fp); break;
        case '\n': fputs("\\n", fp); break;
        case '\r': fputs("\\r", fp); break;
        case '\t': fputs("\\t", fp); break;
        default:
            if (*p < 0x20) fprintf(fp, "\\u%04x", *p);
            else fputc(*p, fp);
        }
    }
    fputc('"', fp);
}

void cli_json_number(FILE *fp, double v)
{
    if (!isfinite(v)) {
        fputs("null", fp);
        return;
    }
    if (v == floor(v) && fabs(v) < 1e15) {
        fprintf(fp, "%.0f", v);
        return;
    }
    /* Shortest form that reads back to the same double. */
    char buf[40];
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) break;
    }
    fputs(buf, fp);
}

void cli_csv_field(FILE *fp, const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"') fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

void cli_progress(const char *label, size_t done, size_t total)
{
    if (!isatty(STDERR_FILENO) || total == 0) return;
    int width = 30, fill = (int)((double)done / (double)total * width);
    fprintf(stderr, "\r%s %zu/%zu [", label, done, total);
    for (int i = 0; i < width; i++) fputc(i < fill ? '#' : ' ', stderr);
    fputc(']', stderr);
    if (done >= total) fputc('\n', stderr);
    fflush(stderr);
}
