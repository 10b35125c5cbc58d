#pragma once
/// The walks of the bidirectional mutation (docs/algorithm.md section 3): path
/// fragments of a fixed number of vertices (no Russian roulette), built from the same
/// propagation and scattering events as every subpath (path/subpath.h: NextVertex,
/// SampleScatter) in the cell model of the media (CellPropagation). Each event samples
/// exactly the density that FullPathDensities (integrators/mlt/path_state.h) states: a
/// BSDF or phase-function direction, then the next interaction along it, in the medium
/// with density avg(sigma_t T), or on the next surface with probability avg(T). Not
/// thread-safe (the Sampler's Rng).

#include <optional>
#include <vector>

#include "mlt/integrators/mlt/path_state.h"
#include "mlt/path/subpath.h"

namespace mlt {

/// Propagation event: the next vertex from `from` along the unit direction `w`
/// (NextVertex; surface vertices marked delta when their BSDF is singular). With
/// `escape`, a ray that leaves the scene gives a vertex at infinity (no light assigned
/// yet: AssignInfiniteLight). Draws two numbers in a scene with media.
std::optional<Hop> Propagate(const Sampler& s, const Vertex& from, const Vec3& w,
                             bool escape = false);
/// Picks which infinite light an escaped vertex reaches, uniformly (one number): the
/// walk's density of that vertex is then its escape probability over the number of
/// infinite lights.
void AssignInfiniteLight(const Sampler& s, Vertex* v);

/// The raster point of a camera ray chosen uniformly over the image. Draws two numbers.
Vec2 SampleRaster(const Sampler& s);

/// Continues a walk from `from` along the unit direction `w`: `count` propagation
/// events, with a scattering event at each new vertex but the last. Appends as
/// ExtendWalk does. With `escapeLast`, the last propagation may leave the scene: its
/// vertex is then at infinity, with an infinite light assigned (AssignInfiniteLight).
bool WalkAlong(const Sampler& s, const Vertex& from, Vec3 w, int count,
               TransportMode mode, std::vector<Vertex>* out, std::vector<RGB>* edgeT,
               bool escapeLast = false);

/// Extends a walk from `start` by exactly `count` vertices (no Russian roulette):
/// `start` is the eye (a camera ray for a uniform raster point), or a surface or
/// medium vertex reached from `prev` (its lobe fields are updated). Appends the new
/// vertices in walk order to `out` and the transmittance of the edge into each to
/// `edgeT`. False when the walk cannot go on (absorbed, escaped, no direction).
bool ExtendWalk(const Sampler& s, Vertex* start, const Vertex* prev, int count,
                TransportMode mode, std::vector<Vertex>* out, std::vector<RGB>* edgeT,
                bool escapeLast = false);

}  // namespace mlt
