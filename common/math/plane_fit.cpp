#include "common/math/plane_fit.h"
