#pragma once
/// A deterministic procedural campfire (.vdb): the shipped vdb_assets/fire.vdb, and a
/// fixture whose grids differ in voxel size and placement. No OpenVDB types; the
/// implementation is in libmlt/src/media/vdb_fire.cpp.
///
/// World space, y up, the fire's base at y = 0, inside [-0.5, 0.5] x [0, 2] x
/// [-0.5, 0.5]. With `resolution` N (voxels along the box's height for the density):
/// - `density` (FloatGrid, fog volume, [0, 1], voxel 2/N): a thin soot inside the
///   flames and a billowing smoke column rising above them;
/// - `temperature` (FloatGrid, fog volume, voxel 4/N, placed a quarter voxel off the
///   density's lattice): thousands of kelvin (up to about 2 = 2000 K at the core), a
///   smooth hot core cooling with height; 0 (0 K) outside;
/// - `flame` (FloatGrid, fog volume, [0, 1], voxel 1/N): turbulent tongues of flame
///   over the base, up to y = 0.8;
/// - `Cd` (Vec3SGrid, [0, 1] per channel, voxel 4/N): the smoke's colour, light grey
///   at the base turning to a sooty grey-brown near the top.
/// Every grid's background is 0; the values are saved as half floats.

#include <string>

namespace mlt {

/// Writes the campfire to `path` atomically. The same arguments always give the same
/// values. Throws std::invalid_argument for `resolution` outside [8, 512]; InputError
/// naming `path` when it cannot be written. Thread-safe for distinct paths.
void WriteFireVolume(int resolution, const std::string& path);

}  // namespace mlt
