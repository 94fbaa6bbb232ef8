#include "lib/filter/covariance.h"
