#include "core/sonar_model.h"
