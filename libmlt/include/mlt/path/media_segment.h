#pragma once
/// Equiangular sampling on the rays of a walk (path/equiangular.h), as pt and bdpt's
/// next-event strategy use it: which lights it aims at, the part of a ray it samples,
/// and the free-flight density its MIS weights stand against.

#include <optional>
#include <utility>
#include <vector>

#include "mlt/media/cell_media.h"
#include "mlt/path/equiangular.h"
#include "mlt/scene/scene.h"

namespace mlt {

/// What every sample of a render shares: the lights equiangular sampling aims at, the
/// cell model its weights use, and the media's bounds. Thread-safe to read.
class EquiangularTargets {
public:
    /// `cells`: the cell model of the scene's media the weights use (null: one of its
    /// own at the marcher's step, built only when some light is a target).
    explicit EquiangularTargets(const Scene& scene, const CellMedia* cells = nullptr);
    /// Whether any light is a target (else nothing below applies).
    bool Any() const { return any_; }
    bool IsTarget(int lightIndex) const { return targets_[size_t(lightIndex)] != 0; }
    const Light& LightAt(int lightIndex) const { return *lights_[size_t(lightIndex)]; }
    const CellMedia& Cells() const { return own_ ? *own_ : *cells_; }
    const AABB& MediaBounds() const { return mediaBounds_; }

private:
    std::vector<const Light*> lights_;
    std::vector<char> targets_;  ///< per light
    bool any_ = false;
    std::optional<CellMedia> own_;
    const CellMedia* cells_ = nullptr;
    AABB mediaBounds_;
};

/// A light that equiangular sampling aims at, in a scene with media: a point or spot
/// light, or an area light whose bounds' half-diagonal is at most a quarter of the
/// scene's. Towards a large light (a ceiling panel, a furnace's walls) the 1/r^2 of a
/// sampled point y varies little along a segment for most y, and a third strategy only
/// adds noise to what light and phase sampling do well (measured: a furnace's standard
/// error up to 17 x).
bool IsEquiangularTarget(const Scene& scene, const Light& light);

/// A ray through the media, for MIS between free-flight and equiangular distance
/// sampling of the light scattered along it. Its segment [a, b] (the media's extent
/// before the surface, up to kEquiangularDepth) takes a DDA over the media's spans,
/// found only when a strategy needs it; the ray's overlap [a0, b0] with the media's
/// bounds holds it and costs a slab test.
class MediaSegment {
public:
    /// `ray` has a unit direction; tMax is where it meets a surface (infinity: none).
    MediaSegment(const Scene& scene, const EquiangularTargets& targets, const Ray& ray,
                 float tMax);
    /// The segment's extent; empty when the ray meets no medium.
    const std::optional<std::pair<float, float>>& Extent() const;
    /// An interval that holds the segment (false: none).
    bool Bound(float* a, float* b) const {
        *a = a0_;
        *b = b0_;
        return inBounds_;
    }
    /// The equiangular strategy towards the point y of light `lightIndex` (-1: a
    /// point that is no light, such as a camera subpath's vertex), or nothing where it
    /// does not sample (FindEquiangular), remembered for the last (light, y):
    /// a delta light's next-event estimate at the free-flight vertex asks again for the
    /// one the equiangular strategy found.
    std::optional<Equiangular> Towards(int lightIndex, const Vec3& y) const;
    /// The weights' stand-in for the free-flight density at distance t: avg(sigma_t T)
    /// in the cell model of the media (exact for homogeneous media). Any positive
    /// function serves, if all strategies' weights use the same one: they then sum to
    /// one.
    double FreeFlightDensity(float t) const;
    /// Power-heuristic shares of free flight and of equiangular sampling towards y
    /// (of light `lightIndex`, as for Towards) in a vertex at distance t that is then
    /// joined to y (everything else is common to both, so the distance densities
    /// alone decide): {1, 0} where equiangular sampling does not aim. They sum to one.
    struct Shares {
        double freeFlight = 1, equiangular = 0;
    };
    Shares SharesAt(int lightIndex, const Vec3& y, float t) const;

    const Ray& GetRay() const { return ray_; }
    const EquiangularTargets& Targets() const { return *targets_; }

private:
    std::optional<std::pair<float, float>> FindExtent() const;

    Ray ray_;
    const MediaSet* media_;
    const EquiangularTargets* targets_;
    float tMax_;
    float a0_ = 0, b0_ = 0;
    bool inBounds_ = false;
    mutable bool found_ = false;
    mutable std::optional<std::pair<float, float>> extent_;
    struct Last {
        int light = -1;
        Vec3 y;
        std::optional<Equiangular> strategy;
    };
    mutable Last last_;
};

/// The equiangular strategy towards the point y of light `lightIndex` on `seg`, or
/// nothing where it does not sample (not a target, too small a span, nothing of the
/// segment lit). For lightIndex -1, y is a point that is no light: only the span
/// counts.
std::optional<Equiangular> FindEquiangular(const MediaSegment& seg, int lightIndex,
                                           const Vec3& y);

}  // namespace mlt
