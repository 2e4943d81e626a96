/* Placeholder so the module builds before its sources land; remove then. */
#include "facet_descriptor.h"
typedef int fct_desc_placeholder_t;
