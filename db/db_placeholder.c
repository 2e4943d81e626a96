/* Placeholder so the module builds before its sources land; remove then. */
#include "facet_db.h"
typedef int fct_db_placeholder_t;
