#include "lib/eval/mot_metrics.h"
