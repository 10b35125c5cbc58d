#pragma once
/// Blackbody colours: Planck's law integrated against the CIE 1931 2-degree
/// colour-matching functions, converted to the renderer's linear Rec.709 RGB (D65
/// white), tabulated once.
///
/// CMFs: the multi-lobe analytic fit of Wyman, Sloan and Shirley 2013 ("Simple
/// Analytic Approximations to the CIE XYZ Color Matching Functions", JCGT 2(2)),
/// integrated from 360 to 830 nm in 1 nm steps. The fit follows the CIE tables near
/// its lobes' peaks, but its x-bar and y-bar tails beyond 700 nm fall to about half of
/// CIE's, which matters where Planck's spectrum climbs steeply into the deep red: on
/// the Planckian locus the chromaticity is within 0.0007 of the published (x, y) from
/// 4000 K up, 0.0025 at 2000 K and 0.011 at 1000 K (test/unit/blackbody_test.cpp).
/// Below the Draper point (about 800 K, where hot bodies begin to glow dull red) the
/// fit's tails give meaningless colours, so the colour of 800 K is used there.
///
/// Normalisation (what vdb media's `blackbody_intensity` multiplies): the colour has
/// luminance Y = 1 and the radiance grows as (T / 1000 K)^4, the Stefan-Boltzmann
/// law for the total radiated power, relative to 1000 K:
///     BlackbodyRadiance(T) = max(0, colour(T)) * (T / 1000 K)^4,
/// so a 1000 K voxel emits a deep orange of luminance 1 per unit length and a 2000 K
/// one 16 times that. (The visible part alone, Planck against Y, grows some 10^4
/// times from 1000 to 2000 K, which no exposure of a fire could hold.)

#include "mlt/core/spectrum.h"

namespace mlt {

/// The table's ends: 0 to 20000 K in 1 K steps, linear interpolation in between;
/// above the last entry the colour of 20000 K is used, below 800 K the colour of
/// 800 K (the radiance keeps its T^4).
constexpr float kBlackbodyMaxKelvin = 20000;
constexpr float kBlackbodyMinColourKelvin = 800;
constexpr float kBlackbodyReferenceKelvin = 1000;

/// CIE 1931 XYZ.
struct XYZ {
    double x = 0, y = 0, z = 0;
};

/// The fit's colour-matching functions at `nm` nanometres.
XYZ CieCmfWyman(double nm);

/// Planck's law against the CMFs at `kelvin` (> 0), up to a positive factor: for
/// chromaticities. Computed each call (for tests and the table).
XYZ BlackbodyXYZ(double kelvin);

/// Linear Rec.709 RGB from XYZ (IEC 61966-2-1 matrix, D65) and back.
RGB Rec709FromXYZ(const XYZ& c);
XYZ XYZFromRec709(const RGB& c);

/// The tabulated colour at `kelvin`, luminance 1, components as computed (negative
/// ones where the colour is outside the Rec.709 gamut: blue below about 1900 K, down
/// to -0.09, and green below about 900 K; see BlackbodyRadiance). kelvin <= 0 or NaN
/// gives the colour at 0 K (that of 800 K). Thread-safe; the first call builds the
/// table (some 10^7 exponentials, tens of ms).
RGB BlackbodyColour(float kelvin);

/// max(0, BlackbodyColour(kelvin)) * (kelvin / 1000)^4: the clamp moves the
/// out-of-gamut colours onto the gamut's edge (raising their luminance by under 1%).
/// 0 for kelvin <= 0 or NaN. Thread-safe.
RGB BlackbodyRadiance(float kelvin);

}  // namespace mlt
