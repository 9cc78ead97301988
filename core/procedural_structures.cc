#include "core/procedural_structures.h"
