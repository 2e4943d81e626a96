/* PLY reader (being written). */
#include "engine_internal.h"

int fcti_read_ply(fct_mesh **out, const char *data, size_t size)
{
    (void)data;
    (void)size;
    *out = NULL;
    return fct_error_set(FCT_ERR_UNSUPPORTED, "PLY reading is not built yet");
}
