#include "mlt/core/sampler.h"

namespace mlt {
namespace {

constexpr uint64_t kSobolTag = 0x6d6c742d736f626cULL;  // "mlt-sobl"
constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

uint32_t ReverseBits(uint32_t v) {
    v = __builtin_bswap32(v);
    v = ((v & 0xf0f0f0f0u) >> 4) | ((v & 0x0f0f0f0fu) << 4);
    v = ((v & 0xccccccccu) >> 2) | ((v & 0x33333333u) << 2);
    return ((v & 0xaaaaaaaau) >> 1) | ((v & 0x55555555u) << 1);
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

/// The second Sobol dimension of point i, bit-reversed (bit r = the digit of 2^-(r+1)).
/// Its generator matrix is the upper-triangular Pascal matrix mod 2 (Burley 2020, sec.
/// 2): by Lucas' theorem binomial(c, r) is odd iff the bits of r are a subset of c's,
/// so digit r is the parity of i's bits c over the supersets c of r, the GF(2) superset
/// sum over the 5 bits of a position, 5 masked shifts (no table, no loop over bits).
uint32_t SobolSecondReversed(uint32_t i) {
    i ^= (i >> 1) & 0x55555555u;
    i ^= (i >> 2) & 0x33333333u;
    i ^= (i >> 4) & 0x0f0f0f0fu;
    i ^= (i >> 8) & 0x00ff00ffu;
    i ^= (i >> 16) & 0x0000ffffu;
    return i;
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

/// The shuffled index, given the point index bit-reversed: a nested uniform scramble of
/// the index (Burley 2020, sec. 4), so that each dimension pair sees the group's points
/// in its own order. The indices [0, 2^k) map onto an aligned block of 2^k points of
/// the sequence, itself a (0,k,2)-net.
uint32_t ShuffledIndex(uint32_t reversedIndex, uint64_t dimSeed) {
    return ReverseBits(ReversedBitOwen(reversedIndex, uint32_t(dimSeed)));
}

/// An Owen-scrambled coordinate from its digits bit-reversed: the scramble works on
/// them directly, one reversal back to a fraction.
uint32_t Scrambled(uint32_t reversedDigits, uint32_t seed) {
    return ReverseBits(ReversedBitOwen(reversedDigits, seed));
}

/// The first coordinate of shuffled point i: its digits bit-reversed are i itself
/// (van der Corput).
uint32_t FirstCoordinate(uint32_t i, uint64_t dimSeed) {
    return Scrambled(i, uint32_t(dimSeed >> 32));
}

/// The second coordinate's seed, from the first's (Wellons' lowbias32 hash).
uint32_t SecondSeed(uint64_t dimSeed) {
    return Hash32(uint32_t(dimSeed >> 32) ^ 0x5bd1e995u);
}

/// Both coordinates of the point whose index, bit-reversed, is `reversedIndex`; the
/// second's digits bit-reversed are the shuffled index's Pascal-matrix product.
SobolPoint ReversedIndexPoint(uint32_t reversedIndex, uint64_t dimSeed) {
    const uint32_t i = ShuffledIndex(reversedIndex, dimSeed);
    return {FirstCoordinate(i, dimSeed),
            Scrambled(SobolSecondReversed(i), SecondSeed(dimSeed))};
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
    return FirstCoordinate(ShuffledIndex(ReverseBits(index), dimSeed), dimSeed);
}

SobolPoint ScrambledSobol(uint32_t index, uint64_t dimSeed) {
    return ReversedIndexPoint(ReverseBits(index), dimSeed);
}

PixelSampler PixelSampler::Sobol(uint64_t scramble, uint32_t index, Rng& stream) {
    return PixelSampler(&stream, scramble, ReverseBits(index), true);
}

uint64_t PixelSampler::SobolScramble(uint64_t seed, uint64_t pixel, int group) {
    return HashSeed(seed ^ kSobolTag, pixel, uint64_t(group));
}

float PixelSampler::Sobol1D(uint32_t dim) const {
    const uint64_t dimSeed = MixBits(scramble_ + (dim + 1) * kGolden);
    return ToFloat(FirstCoordinate(ShuffledIndex(reversedIndex_, dimSeed), dimSeed));
}

Vec2 PixelSampler::Sobol2D(uint32_t dim) const {
    const SobolPoint p =
        ReversedIndexPoint(reversedIndex_, MixBits(scramble_ + (dim + 1) * kGolden));
    return {ToFloat(p.x), ToFloat(p.y)};
}

}  // namespace mlt
