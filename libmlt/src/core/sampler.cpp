#include "mlt/core/sampler.h"

namespace mlt {
namespace {

constexpr uint64_t kSobolTag = 0x6d6c742d736f626cULL;  // "mlt-sobl"
constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

uint32_t ReverseBits(uint32_t v) {
    v = ((v & 0xaaaaaaaau) >> 1) | ((v & 0x55555555u) << 1);
    v = ((v & 0xccccccccu) >> 2) | ((v & 0x33333333u) << 2);
    v = ((v & 0xf0f0f0f0u) >> 4) | ((v & 0x0f0f0f0fu) << 4);
    v = ((v & 0xff00ff00u) >> 8) | ((v & 0x00ff00ffu) << 8);
    return (v >> 16) | (v << 16);
}

/// Base-2 Owen scrambling of a bit-reversed value: bit i of the result is bit i of v
/// flipped by a function of the seed and of v's bits below i (multiplications by even
/// constants and by an odd one, an addition: each carries only upwards). Vegdahl's
/// improvement of the Laine-Karras permutation (psychopath.io, 2021; Cycles'
/// reversed_bit_owen), a bijection of the 32-bit values.
uint32_t ReversedBitOwen(uint32_t v, uint32_t seed) {
    v ^= v * 0x3d20adeau;
    v += seed;
    v *= (seed >> 16) | 1u;
    v ^= v * 0x05526c56u;
    v ^= v * 0x53a22864u;
    return v;
}

/// Nested uniform (Owen) scrambling of v as a fraction v / 2^32 (Burley 2020, sec. 3).
uint32_t OwenScramble(uint32_t v, uint32_t seed) {
    return ReverseBits(ReversedBitOwen(ReverseBits(v), seed));
}

/// The columns of the second Sobol dimension's generator matrix, the upper-triangular
/// Pascal matrix mod 2: column k is binomial(k, i) mod 2 in bit 31 - i (Burley 2020,
/// sec. 2; column 0 is 1/2, column k = column k-1 xor itself shifted by one).
struct PascalColumns {
    uint32_t v[32];
    constexpr PascalColumns() : v() {
        v[0] = 1u << 31;
        for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
    }
};
constexpr PascalColumns kPascal;

/// The second Sobol dimension of point i: the xor of the columns of i's set bits.
uint32_t SobolSecond(uint32_t i) {
    uint32_t y = 0;
    for (; i != 0; i &= i - 1) y ^= kPascal.v[__builtin_ctz(i)];
    return y;
}

/// A 32-bit integer hash (Wellons' lowbias32), for the second coordinate's seed.
uint32_t Hash32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/// A 32-bit fraction as a float in [0, 1): its top 24 bits, exactly (no rounding up
/// across the boundary of an elementary interval, never 1).
float ToFloat(uint32_t u) { return float(u >> 8) * 0x1p-24f; }

/// The shuffled index: a nested uniform scramble of the point index (Burley 2020,
/// sec. 4), so that each dimension pair sees the group's points in its own order. The
/// indices [0, 2^k) map onto an aligned block of 2^k points of the sequence, itself a
/// (0,k,2)-net.
uint32_t ShuffledIndex(uint32_t index, uint64_t dimSeed) {
    return OwenScramble(index, uint32_t(dimSeed));
}

/// The first (van der Corput) coordinate of shuffled point i, Owen-scrambled: its
/// value is ReverseBits(i), so the scramble works on i directly.
uint32_t FirstCoordinate(uint32_t i, uint64_t dimSeed) {
    return ReverseBits(ReversedBitOwen(i, uint32_t(dimSeed >> 32)));
}

}  // namespace

const char* ToString(SamplerKind kind) {
    return kind == SamplerKind::Sobol ? "sobol" : "independent";
}

std::optional<SamplerKind> ParseSamplerKind(const std::string& name) {
    if (name == "sobol") return SamplerKind::Sobol;
    if (name == "independent") return SamplerKind::Independent;
    return std::nullopt;
}

uint32_t ScrambledSobol1D(uint32_t index, uint64_t dimSeed) {
    return FirstCoordinate(ShuffledIndex(index, dimSeed), dimSeed);
}

SobolPoint ScrambledSobol(uint32_t index, uint64_t dimSeed) {
    const uint32_t i = ShuffledIndex(index, dimSeed);
    const uint32_t ySeed = Hash32(uint32_t(dimSeed >> 32) ^ 0x5bd1e995u);
    return {FirstCoordinate(i, dimSeed), OwenScramble(SobolSecond(i), ySeed)};
}

uint64_t PixelSampler::SobolScramble(uint64_t seed, uint64_t pixel, int group) {
    return HashSeed(seed ^ kSobolTag, pixel, uint64_t(group));
}

float PixelSampler::Sobol1D(uint32_t dim) const {
    return ToFloat(ScrambledSobol1D(index_, MixBits(scramble_ + (dim + 1) * kGolden)));
}

Vec2 PixelSampler::Sobol2D(uint32_t dim) const {
    const SobolPoint p = ScrambledSobol(index_, MixBits(scramble_ + (dim + 1) * kGolden));
    return {ToFloat(p.x), ToFloat(p.y)};
}

}  // namespace mlt
