#include "core/collision_checker.h"
