#include "lib/filter/kalman.h"
