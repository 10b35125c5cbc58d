#pragma once
/// The random numbers of one pixel sample of pt and bdpt (docs/accuracy.md, "The
/// samplers"). Variants (render.sampler):
///
/// - `independent`: every number from the sample's PCG32 stream in the order drawn,
///   whatever its dimension (the renderer's behaviour before samplers; mlt).
/// - `sobol`: each dimension a randomised (0,2)-sequence over the samples of one
///   sample group of a pixel: the first two Sobol dimensions (van der Corput and its
///   Pascal-matrix partner), the point index shuffled by a nested uniform scramble and
///   each coordinate Owen-scrambled, with hashes seeded per (seed, pixel, group,
///   dimension) (Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4); the
///   hash is Vegdahl's improvement of the Laine-Karras permutation, as in Cycles).
///   The groups' scrambles are independent, so their means are independent unbiased
///   estimates and the variance layer (integrators/sample_groups.h) stays valid.
///
/// Dimensions are named, not counted: a use (SampleUse) at a bounce always reads the
/// same dimension (SampleDim), so a path that skips a draw does not shift the others.
/// Numbers whose count varies (free flights, delta and ratio tracking, marchers) come
/// from Stream(), a PCG32 stream of the sample's own, so the media never shift the
/// structured dimensions. A PixelSampler is a small value (copy it freely); it is as
/// thread-safe as its stream (one per sample).

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "mlt/core/rng.h"
#include "mlt/core/vec.h"

namespace mlt {

enum class SamplerKind { Independent, Sobol };

/// "independent" or "sobol", the names of render.sampler.
const char* ToString(SamplerKind kind);
/// The kind named `name`; empty when it names none.
std::optional<SamplerKind> ParseSamplerKind(const std::string& name);

/// What a dimension of a bounce is used for. Each bounce owns kSampleUses dimensions.
enum class SampleUse : uint32_t {
    LightChoice,          ///< next-event estimation: which light (1D)
    LightPoint,           ///< its point or direction (2D, Light::SampleLi's u)
    LightSub,             ///< its third number (1D, SampleLi's uc)
    Lobe,                 ///< BSDF or phase lobe of the camera-side walk (1D)
    Direction,            ///< its direction (2D)
    Roulette,             ///< Russian roulette of the camera-side walk (1D)
    EquiangularChoice,    ///< pt: the light equiangular sampling aims at (1D)
    EquiangularPoint,     ///< its SampleLi u (2D)
    EquiangularSub,       ///< its SampleLi uc (1D)
    EquiangularDistance,  ///< the distance along the ray (1D)
    LightLobe,            ///< bdpt's light subpath: lobe (1D)
    LightDirection,       ///< its direction (2D)
    LightRoulette,        ///< its Russian roulette (1D)
    EmitChoice,           ///< bdpt: the light the light subpath starts on (1D)
    EmitPoint,            ///< Light::SampleLe's uPos (2D)
    EmitDirection,        ///< its uDir (2D)
    EmitSub,              ///< its uc (1D)
    Count
};
constexpr uint32_t kSampleUses = uint32_t(SampleUse::Count);

/// The raster point's dimension (the first); a lens would take the next.
constexpr uint32_t kPixelDim = 0;
/// The dimension of `use` at bounce `bounce` >= 0 (the vertex index of the walk
/// counted from the camera, or from the light for the light subpath's uses).
constexpr uint32_t SampleDim(int bounce, SampleUse use) {
    return 2 + uint32_t(bounce) * kSampleUses + uint32_t(use);
}

/// Point `index` of the (0,2)-sequence of dimension pair `dimSeed` (a hash of the
/// pixel, group and dimension): x and y as 32-bit fractions (value / 2^32).
struct SobolPoint {
    uint32_t x, y;
};
SobolPoint ScrambledSobol(uint32_t index, uint64_t dimSeed);
/// Its first coordinate alone (cheaper: no Pascal-matrix product).
uint32_t ScrambledSobol1D(uint32_t index, uint64_t dimSeed);

class PixelSampler {
public:
    /// Every number from `rng`, in the order drawn.
    static PixelSampler Independent(Rng& rng) { return PixelSampler(&rng, 0, 0, false); }
    /// Point `index` of the sequences scrambled by `scramble` (SobolScramble of the
    /// sample's pixel and group); `stream` for Stream().
    static PixelSampler Sobol(uint64_t scramble, uint32_t index, Rng& stream);
    /// The scramble of sample group `group` of pixel `pixel` in a render of `seed`.
    static uint64_t SobolScramble(uint64_t seed, uint64_t pixel, int group);

    /// A number in [0, 1) of dimension `dim` (SampleDim).
    float Get1D(uint32_t dim) const { return sobol_ ? Sobol1D(dim) : rng_->Uniform(); }
    /// A point in [0, 1)^2 of dimension `dim`: with `sobol`, the points of one group
    /// of a pixel at indices [0, 2^k) form a (0,k,2)-net.
    Vec2 Get2D(uint32_t dim) const { return sobol_ ? Sobol2D(dim) : rng_->Uniform2(); }
    /// The raster point's offset in its pixel (or stratum).
    Vec2 GetPixel2D() const { return Get2D(kPixelDim); }
    /// The stream of draws whose count varies (media); with `independent` the stream
    /// all numbers come from.
    Rng& Stream() const { return *rng_; }
    bool IsSobol() const { return sobol_; }

private:
    PixelSampler(Rng* rng, uint64_t scramble, uint32_t reversedIndex, bool sobol)
        : rng_(rng), scramble_(scramble), reversedIndex_(reversedIndex), sobol_(sobol) {}
    float Sobol1D(uint32_t dim) const;
    Vec2 Sobol2D(uint32_t dim) const;

    Rng* rng_;
    uint64_t scramble_;
    uint32_t reversedIndex_;  ///< the point index, bit-reversed (what the shuffle takes)
    bool sobol_;

    friend std::ostream& operator<<(std::ostream& os, const PixelSampler& s) {
        if (!s.sobol_) return os << "PixelSampler{independent " << *s.rng_ << "}";
        return os << "PixelSampler{sobol scramble=" << s.scramble_
                  << " reversed index=" << s.reversedIndex_ << "}";
    }
};

}  // namespace mlt
