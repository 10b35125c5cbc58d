#pragma once
/// Deliberate faults for the sensitivity check of the statistical tests: a test suite
/// that passes on wrong code proves nothing, so scripts/stat-sweep.sh reruns the tests
/// with one of these switched on and expects them to fail. Off unless the environment
/// variable MLT_TEST_FAULT names a fault; never set it for a real render.
///
/// Thread-safe: the variable is read once, on first use.

#include <string>

namespace mlt {

enum class Fault {
    None,
    /// MLT's chains evaluate f(x) without the transmittance of medium edges (b, the
    /// bootstrap and the other integrators are untouched): "mlt-transmittance".
    MltTransmittance,
    /// The path tracer's next-event shadow rays ignore the media: "pt-transmittance".
    PtTransmittance,
    /// The sensor perturbation's T(x -> y) leaves out the camera's raster-to-solid-angle
    /// Jacobian (the ray density at y's image point): "sensor-jacobian".
    SensorJacobian,
    /// Delta refractions enter light-side densities (bdpt's MIS, FullPathDensities, the
    /// light perturbation's T) with their lobe probability alone, without the Jacobian
    /// J = (eta_E / eta_L)^2 |cos_E| / |cos_L| that puts them in f's measure
    /// (path/vertex.h: RefractionJacobian): "refraction-jacobian".
    WrongRefractionJacobian,
};

/// The fault named by MLT_TEST_FAULT (None when unset or unknown).
Fault ActiveFault();
inline bool FaultActive(Fault f) { return ActiveFault() == f; }
/// The names MLT_TEST_FAULT accepts, for the sweep script.
std::string FaultNames();

}  // namespace mlt
