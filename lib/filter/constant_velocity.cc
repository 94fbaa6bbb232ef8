#include "lib/filter/constant_velocity.h"
