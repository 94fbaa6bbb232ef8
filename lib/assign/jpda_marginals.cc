#include "lib/assign/jpda_marginals.h"
