#pragma once
/// Scattering and propagation events in the cell model of the media (docs/algorithm.md
/// section 3): the random walks of the bootstrap's subpaths and of the bidirectional
/// mutation. Each event samples exactly the density that FullPathDensities
/// (integrators/mlt/path_state.h) states: a BSDF or phase-function direction, then
/// the next interaction along it, in the medium with density avg(sigma_t T), or on
/// the next surface with probability avg(T). Not thread-safe (the Sampler's Rng).

#include <optional>
#include <vector>

#include "mlt/integrators/mlt/path_state.h"

namespace mlt {

/// The next interaction from `from` along the unit direction `w`.
struct Hop {
    Vertex v;        ///< the new vertex (type, position, coefficients, BSDF)
    RGB T;           ///< transmittance of the edge from `from`
    double pdf = 0;  ///< propagation density (medium) or probability (surface)
};
/// Propagation event: traces the ray and samples a free flight before the surface it
/// hits. A ray that leaves the scene gives, with `escape` and when the scene has
/// infinite lights, a vertex at infinity (no light assigned yet: AssignInfiniteLight),
/// and is empty otherwise; so is an opaque edge. From a light vertex at infinity the
/// ray starts on its emission disk and a collision before it counts as absorption.
/// Draws two numbers.
std::optional<Hop> Propagate(const Sampler& s, const Vertex& from, const Vec3& w,
                             bool escape = false);
/// Picks which infinite light an escaped vertex reaches, uniformly (one number): the
/// walk's density of that vertex is then its escape probability over the number of
/// infinite lights.
void AssignInfiniteLight(const Sampler& s, Vertex* v);

/// A direction sampled at a vertex.
struct ScatterSample {
    Vec3 wi;     ///< unit, world
    RGB weight;  ///< f |cos| / pdf (surfaces), sigma_s f_p / pdf (media)
};
/// Scattering event at `v` (a surface or medium vertex) for the unit direction `wo`
/// pointing back along the walk; sets v's singular-lobe fields (delta, fDelta,
/// deltaPdf) when a singular lobe is sampled. `mode` is Importance on the light side.
/// Draws three numbers.
std::optional<ScatterSample> ScatterAt(const Sampler& s, Vertex* v, const Vec3& wo,
                                       TransportMode mode);

/// A light vertex sampled as light subpaths start: a light chosen in proportion to
/// power, a point and an emitted direction (Light::SampleLe). Draws six numbers.
struct LightStart {
    Vertex v;       ///< at infinity for infinite lights (p on the emission disk)
    Vec3 w;         ///< emitted unit direction
    RGB Le;         ///< what the light emits along w
    double pmf;     ///< probability of the light
    double pdfPos;  ///< light pmf times the area density of the point (disk point)
    double pdfDir;  ///< solid-angle density of w
    /// LightOriginDensity of v: pmf * pdfPos, or pmf * pdfDir at infinity.
    double OriginDensity() const;
};
std::optional<LightStart> SampleLightStart(const Sampler& s);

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
