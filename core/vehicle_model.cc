#include "core/vehicle_model.h"
