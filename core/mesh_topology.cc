#include "core/mesh_topology.h"
