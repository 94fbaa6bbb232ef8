#include "lib/io/track_file.h"
