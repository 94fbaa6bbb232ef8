#include "lib/filter/imm_filter.h"
