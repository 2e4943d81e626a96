/* Placeholder so the module builds before its sources land; remove then. */
#include "facet_render.h"
typedef int fct_render_placeholder_t;
