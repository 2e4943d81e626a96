/* FLANN, loaded when the first kd-tree index is opened (dlopen), not
 * linked: it is C++ and brings libstdc++ and libgomp, whose symbol binding
 * would cost every facetdb process several milliseconds at start, for the
 * commands that never search (db_index_internal.h). */
#include "db_index_internal.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef FCT_FLANN_SONAME
#define FCT_FLANN_SONAME "libflann.so.1.9"
#endif

fcti_flann fcti_fl;

static pthread_once_t flann_once = PTHREAD_ONCE_INIT;
static const char *flann_name;

/* FACETDB_FLANN names another FLANN build (a path or a SONAME). */
static void flann_init(void)
{
    const char *env = getenv("FACETDB_FLANN");
    flann_name = env && *env ? env : FCT_FLANN_SONAME;
    void *h = dlopen(flann_name, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        snprintf(fcti_fl.why, sizeof fcti_fl.why, "%s", e ? e : "not found");
        return;
    }
    /* dlsym returns data and functions alike as void *; POSIX makes the
     * conversion to a function pointer valid, ISO C does not mention it. */
#define SYM(field, name)                                                                           \
    do {                                                                                           \
        void *s_ = dlsym(h, name);                                                                 \
        if (!s_) {                                                                                 \
            snprintf(fcti_fl.why, sizeof fcti_fl.why, "symbol %s missing", name);                  \
            return;                                                                                \
        }                                                                                          \
        memcpy(&fcti_fl.field, &s_, sizeof s_);                                                    \
    } while (0)
    SYM(set_distance_type, "flann_set_distance_type");
    SYM(build_index, "flann_build_index");
    SYM(save_index, "flann_save_index");
    SYM(load_index, "flann_load_index");
    SYM(free_index, "flann_free_index");
    SYM(find_nn_index, "flann_find_nearest_neighbors_index");
    SYM(defaults, "DEFAULT_FLANN_PARAMETERS");
#undef SYM
    /* Global to the process: set once, before any index exists. */
    fcti_fl.set_distance_type(FLANN_DIST_MANHATTAN, 0);
    fcti_fl.ok = 1; /* the handle stays open for the process */
}

/* Load FLANN once; 0, or the error naming the library. */
int fcti_flann_ready(void)
{
    pthread_once(&flann_once, flann_init);
    if (fcti_fl.ok) return 0;
    return fct_error_set(FCT_ERR_INDEX,
                         "cannot load FLANN ('%s': %s): install the Debian package 'libflann1.9'",
                         flann_name, fcti_fl.why);
}
