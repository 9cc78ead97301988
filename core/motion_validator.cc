#include "core/motion_validator.h"
