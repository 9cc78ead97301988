#include "core/mesh_cleaning.h"
