#include "lib/sim/point_targets.h"
