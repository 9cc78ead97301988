#include "core/mesh_loader.h"
