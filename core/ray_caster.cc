#include "core/ray_caster.h"
