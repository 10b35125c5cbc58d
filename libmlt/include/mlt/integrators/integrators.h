#pragma once
/// The list of integrators. Adding one touches: its class, this list, MakeIntegrator in
/// src/integrators/integrators.cpp, and its tests.

#include "mlt/integrators/auto_select.h"
#include "mlt/integrators/bdpt.h"
#include "mlt/integrators/mlt.h"
#include "mlt/integrators/path_tracer.h"
