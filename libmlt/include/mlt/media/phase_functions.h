#pragma once
/// The list of phase function variants (the interface is in phase_function.h). Adding
/// one touches four places: its class (a header and a source file in this folder),
/// this list, its line in the scene builder, and its tests (test/stat/phase_test.cpp).

#include "mlt/media/henyey_greenstein.h"
#include "mlt/media/isotropic_phase.h"
#include "mlt/media/phase_function.h"
#include "mlt/media/schlick_mix.h"
#include "mlt/media/schlick_phase.h"
