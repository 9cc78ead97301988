#include "core/node_index.h"
