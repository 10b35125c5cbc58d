#pragma once
/// All the media of a scene, and propagation through them: free-flight sampling and
/// transmittance along a ray, by one of four strategies (docs/algorithm.md section 3):
///
/// - equidistant, stratified, random_offset: ray marching of the optical depth on a
///   lattice of step `step * voxel size` that starts where the ray enters the media;
///   the sample of each segment is at its middle, at a fresh random point, or at one
///   random offset shared by the whole ray (Pauly et al. 2000, the default). The
///   medium is then the piecewise-constant function of those samples, and the
///   marcher samples its free-flight density exactly: consistent, biased for finite
///   steps (see docs/media.md).
/// - delta: unbiased null-collision tracking against the spans' majorants: spectral
///   delta tracking (Kutz et al. 2017) for free flights, ratio tracking (Novak et al.
///   2014) for transmittance.
///
/// Spans where every medium present is homogeneous are integrated in closed form by
/// the marching strategies. Chromatic media: the free-flight density is the average
/// over the three channels of each channel's density (one-sample MIS, balance
/// heuristic), so weights stay bounded. Thread-safe; Rng and scratch are the caller's.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/media/medium.h"

namespace mlt {

enum class MarchMethod { Equidistant, Stratified, RandomOffset, Delta };

/// "equidistant" | "stratified" | "random_offset" | "delta"; false if unknown.
bool ParseMarchMethod(const std::string& name, MarchMethod* method);
std::string ToString(MarchMethod m);

struct MarchSettings {
    MarchMethod method = MarchMethod::RandomOffset;
    float stepVoxels = 0.5f;  ///< base step, in voxels of the finest grid
    float stepGrowth = 0;     ///< the step grows by this fraction per unit of distance
                              ///< between the camera and the ray's origin
    Vec3 eye;                 ///< camera position, for stepGrowth
};

/// The media present at one point: each medium's sigma_s (for the phase mixture), the
/// total sigma_t and emission.
struct MediumPoint {
    static constexpr int kMaxMedia = 8;
    int count = 0;
    int medium[kMaxMedia] = {};
    RGB sigma_s[kMaxMedia];
    RGB sigma_t;  ///< total over the media
    RGB Le;       ///< total emission (radiance per unit length)

    /// Adds medium i's coefficients (media beyond kMaxMedia still count in the totals).
    void Add(int i, const MediumCoefficients& c);
};

/// Outcome of sampling the distance to the next interaction in [0, tMax].
struct FreeFlight {
    bool scattered = false;  ///< a medium interaction before tMax
    float t = 0;             ///< its ray parameter (tMax when not scattered)
    /// Throughput factor: T(t) / pdf(t) when scattered (the vertex then multiplies by
    /// sigma_s f_p), T(tMax) / P(pass) otherwise. For a grey medium 1/sigma_t and 1.
    RGB weight{1};
    RGB T{1};  ///< transmittance to t (marching strategies)
    /// Density of t (scattered) or the probability of passing tMax, for marching
    /// strategies; 0 when unknown (delta tracking).
    float pdf = 1;
    MediumPoint point;  ///< coefficients at the interaction
};

/// A direction sampled at a medium vertex, with the vertex's scattering factor.
struct MediumScatter {
    Vec3 wi;
    RGB f;          ///< sum over media of sigma_s f_p(wo, wi)
    float pdf = 0;  ///< solid-angle density of wi
};

class MediaSet {
public:
    MediaSet() = default;
    MediaSet(std::vector<MediumPtr> media, const MarchSettings& settings);

    bool Empty() const { return media_.empty(); }
    const std::vector<MediumPtr>& Media() const { return media_; }
    const MarchSettings& Settings() const { return settings_; }
    bool AnyEmits() const { return anyEmits_; }

    /// Samples the next interaction along `ray` (unit direction) before `tMax`.
    FreeFlight SampleFreeFlight(const Ray& ray, float tMax, Rng& rng) const;
    /// The marched transmittance below which the rest of a march plays Russian
    /// roulette (Transmittance).
    static constexpr float kTransmittanceRoulette = 0.05f;
    /// Transmittance along `ray` (unit direction) from 0 to `tMax`, estimated by the
    /// chosen strategy (exact for homogeneous spans with marching strategies). Marched
    /// through a grid, once the largest channel's is below kTransmittanceRoulette, the
    /// rest plays Russian roulette (unbiased; it saves the steps a shadow ray would take
    /// through an almost opaque cloud to e^-104).
    RGB Transmittance(const Ray& ray, float tMax, Rng& rng) const;
    /// The media and their coefficients at `p` (world).
    MediumPoint At(const Vec3& p) const;
    /// The media whose bounds hold p (bit i = medium i).
    uint32_t MaskAt(const Vec3& p) const;
    /// The coefficients of the media in `mask`, homogeneous media at p and grid media at
    /// `gridPoint` (At passes p twice; the cell model, media/cell_media.h, a cell
    /// centre).
    MediumPoint Evaluate(const Vec3& p, const Vec3& gridPoint, uint32_t mask) const;
    /// The total sigma_t of Evaluate only.
    RGB SigmaT(const Vec3& p, const Vec3& gridPoint, uint32_t mask) const;

    /// Scattering factor of a medium vertex, sum of sigma_s f_p over the media there
    /// (docs/algorithm.md section 2), for unit world directions wo, wi.
    RGB ScatterEval(const MediumPoint& mp, const Vec3& wo, const Vec3& wi) const;
    /// Density of SampleScatter: the phase functions mixed in proportion to the
    /// average of each medium's sigma_s.
    float ScatterPdf(const MediumPoint& mp, const Vec3& wo, const Vec3& wi) const;
    /// Picks a medium with `uc`, samples its phase function with `u`.
    std::optional<MediumScatter> SampleScatter(const MediumPoint& mp, const Vec3& wo,
                                               float uc, Vec2 u) const;

    /// Disjoint spans of all media along the ray, with summed majorants and the set of
    /// media present (bit i = medium i). Exposed for tests and benchmarks.
    struct Span {
        float t0, t1, majorant;
        bool constant;
        uint32_t mask;
    };
    void CollectSpans(const Ray& ray, float tMax, std::vector<Span>* out) const;

private:
    MediumPoint Evaluate(const Vec3& p, uint32_t mask) const {
        return Evaluate(p, p, mask);
    }
    /// Total sigma_t only: the marchers' inner loop.
    RGB SigmaT(const Vec3& p, uint32_t mask) const;
    /// Where medium i is evaluated: p if homogeneous, else gridPoint.
    const Vec3& PointFor(int i, const Vec3& p, const Vec3& gridPoint) const {
        return (homogeneous_ >> i) & 1u ? p : gridPoint;
    }
    float StepLength(const Ray& ray) const;
    FreeFlight MarchFreeFlight(const Ray& ray, const std::vector<Span>& spans, float tMax,
                               Rng& rng) const;
    FreeFlight TrackFreeFlight(const Ray& ray, const std::vector<Span>& spans, float tMax,
                               Rng& rng) const;
    RGB MarchTransmittance(const Ray& ray, const std::vector<Span>& spans,
                           Rng& rng) const;
    RGB RatioTrackTransmittance(const Ray& ray, const std::vector<Span>& spans,
                                Rng& rng) const;

    std::vector<MediumPtr> media_;
    /// One homogeneous medium filling the scene (fog): its coefficients, so that the
    /// spans, sigma_t and the point need no call into the medium.
    std::optional<MediumCoefficients> fill_;
    MarchSettings settings_;
    float minVoxel_ = kInfinity;
    uint32_t homogeneous_ = 0;  ///< bit i: medium i is homogeneous
    bool anyEmits_ = false;
};

}  // namespace mlt
