#pragma once
/// The list of light variants. Adding one touches: its class, this list, the builder
/// line in scene/scene_builder.cpp, and test/unit/lights_test.cpp.

#include "mlt/lights/area_light.h"
#include "mlt/lights/environment_light.h"
#include "mlt/lights/point_light.h"
#include "mlt/lights/spot_light.h"
#include "mlt/lights/sun_light.h"
