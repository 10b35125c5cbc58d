#pragma once
/// How walks and connections cross the media: the propagation model under the one
/// BDPT (path/subpath.h, path/connect.h). Two models:
///
/// - MarcherPropagation (pt, bdpt, medium emission): the scene's marcher
///   (MediaSet::SampleFreeFlight, Transmittance) with its own random numbers. The
///   densities use the marcher's estimate of each edge, which is exactly the density
///   of a marching strategy's free flights; delta tracking has no density of its
///   distances, so then the deterministic cell model of the same media stands in for
///   it (media/cell_media.h), and MIS weights stay a function of the path alone.
/// - CellPropagation (mlt): the cell model alone, exact and deterministic, so that f
///   and every density of Metropolis light transport are functions of the path.
///
/// A free flight leaves a vertex along a ray spawned at it. From a light vertex at
/// infinity the ray starts on the emission disk, and the media between infinity and
/// the disk attenuate it too (the marcher's estimate of them is a factor of its own,
/// Flight::prefix; the cell model counts a collision there as absorption).
/// Thread-safe; the Rng is the caller's.

#include <optional>

#include "mlt/core/rng.h"
#include "mlt/media/cell_media.h"
#include "mlt/path/vertex.h"

namespace mlt {

/// The outcome of a free flight from a vertex.
struct Flight {
    bool scattered = false;  ///< a medium interaction before the surface (or infinity)
    Vec3 p;                  ///< where (scattered)
    MediumPoint point;       ///< the coefficients there (scattered)
    /// Throughput factor: T / pdf, or the tracker's weight; zero when absorbed.
    RGB weight{1};
    /// From infinity, the marcher's transmittance estimate between infinity and the
    /// disk: a factor of the walk's beta, not of the roulette's throughput (pbrt's
    /// convention). 1 otherwise, and for the cell model (its weight includes it).
    RGB prefix{1};
    RGB T{1};  ///< transmittance from the vertex to p (or on to the surface), estimate
};

class Propagation {
public:
    virtual ~Propagation() = default;
    virtual bool Empty() const = 0;
    /// Free flight from `from` along `ray` (spawned at from; unit direction) before the
    /// surface `hit` (null: the ray leaves the scene).
    virtual Flight SampleFreeFlight(const Vertex& from, const Ray& ray,
                                    const SurfaceInteraction* hit, Rng& rng) const = 0;
    /// Transmittance of the edge a-b (either may be at infinity), as the model
    /// estimates it; visibility is the caller's.
    virtual RGB Transmittance(const Vertex& a, const Vertex& b, Rng& rng) const = 0;
    /// The transmittance densities use for the edge a-b whose estimate is `estimate`.
    virtual RGB DensityT(const Vertex& a, const Vertex& b, const RGB& estimate) const = 0;
    /// The media's coefficients at p, as the model's flights find them.
    virtual MediumPoint PointAt(const Vec3& p) const = 0;
};

class MarcherPropagation final : public Propagation {
public:
    explicit MarcherPropagation(const MediaSet& media);
    bool Empty() const override { return media_.Empty(); }
    Flight SampleFreeFlight(const Vertex& from, const Ray& ray,
                            const SurfaceInteraction* hit, Rng& rng) const override;
    RGB Transmittance(const Vertex& a, const Vertex& b, Rng& rng) const override;
    RGB DensityT(const Vertex& a, const Vertex& b, const RGB& estimate) const override;
    MediumPoint PointAt(const Vec3& p) const override { return media_.At(p); }
    /// Whether densities use the cell model (delta tracking) rather than estimates.
    bool Deterministic() const { return bool(cells_); }

private:
    const MediaSet& media_;
    std::optional<CellMedia> cells_;  // set under delta tracking
};

class CellPropagation final : public Propagation {
public:
    explicit CellPropagation(const CellMedia& media) : media_(media) {}
    bool Empty() const override { return media_.Empty(); }
    /// Draws two numbers when the scene has media: the channel and the distance.
    Flight SampleFreeFlight(const Vertex& from, const Ray& ray,
                            const SurfaceInteraction* hit, Rng& rng) const override;
    /// Exact: EdgeT; draws nothing.
    RGB Transmittance(const Vertex& a, const Vertex& b, Rng& rng) const override;
    RGB DensityT(const Vertex&, const Vertex&, const RGB& estimate) const override {
        return estimate;  // the estimates are exact
    }
    MediumPoint PointAt(const Vec3& p) const override { return media_.At(p); }
    const CellMedia& Media() const { return media_; }

private:
    const CellMedia& media_;
};

/// Transmittance of the edge a-b (either may be at infinity) in the cell model.
RGB EdgeT(const CellMedia& media, const Vertex& a, const Vertex& b);

}  // namespace mlt
