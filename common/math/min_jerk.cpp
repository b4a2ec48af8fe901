#include "common/math/min_jerk.h"
