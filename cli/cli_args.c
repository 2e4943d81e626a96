/* Option and argument parsing shared by the commands: the wording of
 * usage errors, numbers, and the threshold lists (cli.h). */
#include "cli.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cli_option_error(const char *cmd, int c, char **argv)
{
    const char *arg = optind > 0 ? argv[optind - 1] : "";
    int is_long = !strncmp(arg, "--", 2);
    const char *eq = is_long ? strchr(arg, '=') : NULL;
    if (c == ':') {
        if (!is_long && optopt) return cli_usage_error(cmd, "option '-%c' needs a value", optopt);
        return cli_usage_error(cmd, "option '%s' needs a value", arg);
    }
    if (is_long && eq && optopt) /* a known flag given "=value" */
        return cli_usage_error(cmd, "option '%.*s' takes no value", (int)(eq - arg), arg);
    if (!is_long && optopt) return cli_usage_error(cmd, "unknown option '-%c'", optopt);
    return cli_usage_error(cmd, "unknown option '%s'", arg);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
    if (fmt) { /* NULL: the usage alone */
        va_list ap;
        fprintf(stderr, "facetdb %s: ", cmd);
        va_start(ap, fmt);
        vfprintf(stderr, fmt, ap);
        va_end(ap);
        fputc('\n', stderr);
    }
    cli_print_usage(stderr, cmd);
    return CLI_USAGE;
}

int cli_parse_doubles(const char *s, double *out, int cap)
{
    int n = 0;
    const char *p = s;
    if (!s || !*s) return -1;
    for (;;) {
        char *end;
        double v = strtod(p, &end);
        /* ERANGE is not tested: an overflow returns HUGE_VAL, infinite and
         * refused below, and an underflow the nearest double (1e-400 is 0,
         * as in awk or Python). */
        if (end == p || !isfinite(v) || n >= cap) return -1;
        out[n++] = v + 0.0; /* -0 (or -1e-400) is 0 */
        if (*end == '\0') return n;
        if (*end != ',') return -1;
        p = end + 1;
    }
}

int cli_parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    if (!s || !*s) return -1;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (*end || errno || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

int cli_cpu_count(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* What each command's threshold option accepts, and how it words a
 * refusal.  The ranges differ: index stores only thresholds in (0, 1] and
 * refuses a repeat; the others take any cosine in [-1, 1].  Every command
 * parses with cli_parse_eps, so one place holds them all. */
static const struct {
    const char *cmd;
    double lo;
    int lo_open, unique;
} eps_rules[] = {
    [CLI_EPS_POLYGONIZE] = {"polygonize", -1, 0, 0}, [CLI_EPS_RENDER] = {"render", -1, 0, 0},
    [CLI_EPS_RENDER_LIST] = {"render", -1, 0, 0},    [CLI_EPS_SWEEP] = {"sweep", -1, 0, 0},
    [CLI_EPS_SIGNATURE] = {"signature", -1, 0, 0},   [CLI_EPS_INDEX] = {"index", 0, 1, 1},
};

/* The usage error for `text`, not a list of up to cap finite numbers. */
static int eps_not_list(cli_eps_use use, const char *text, int cap)
{
    const char *cmd = eps_rules[use].cmd;
    switch (use) {
    case CLI_EPS_RENDER_LIST:
        return cli_usage_error(cmd, "'%s' is not a list of up to %d thresholds", text, cap);
    case CLI_EPS_SWEEP:
        return cli_usage_error(cmd, "'%s' is not a list of up to %d numbers", text, cap);
    case CLI_EPS_SIGNATURE: return cli_usage_error(cmd, "--eps wants numbers like 0.985");
    case CLI_EPS_INDEX:
        return cli_usage_error(cmd, "--eps wants up to %d numbers like 0.985,0.945", cap);
    default: return cli_usage_error(cmd, "eps '%s' is not a number in [-1, 1]", text);
    }
}

/* The usage error for a value v of `text` out of the command's range. */
static int eps_out_of_range(cli_eps_use use, const char *text, double v)
{
    const char *cmd = eps_rules[use].cmd;
    switch (use) {
    case CLI_EPS_RENDER_LIST: return cli_usage_error(cmd, "threshold %g is not in [-1, 1]", v);
    case CLI_EPS_SWEEP:
    case CLI_EPS_SIGNATURE: return cli_usage_error(cmd, "eps %g is not in [-1, 1]", v);
    case CLI_EPS_INDEX: return cli_usage_error(cmd, "--eps values must lie in (0, 1]");
    default: return cli_usage_error(cmd, "eps '%s' is not a number in [-1, 1]", text);
    }
}

int cli_parse_eps(double *out, int *n, int cap, const char *text, cli_eps_use use)
{
    int k = cli_parse_doubles(text, out, cap);
    if (k < 1) return eps_not_list(use, text, cap);
    for (int i = 0; i < k; i++) {
        double v = out[i];
        int low = eps_rules[use].lo_open ? !(v > eps_rules[use].lo) : !(v >= eps_rules[use].lo);
        if (low || !(v <= 1)) return eps_out_of_range(use, text, v);
        /* A repeat would store every polygonization twice. */
        for (int j = 0; eps_rules[use].unique && j < i; j++)
            if (out[j] == v)
                return cli_usage_error(eps_rules[use].cmd,
                                       "--eps gives %g twice: list each threshold once", v);
    }
    *n = k;
    return CLI_OK;
}
