#pragma once
/// The list of medium variants and phase functions. Adding a medium touches: its class,
/// this list, the builder line in scene/scene_builder.cpp, and its test.

#include "mlt/media/homogeneous_medium.h"
#include "mlt/media/phase_functions.h"
#include "mlt/media/vdb_medium.h"
