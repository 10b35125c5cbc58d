#pragma once
/// PCG32 random streams (O'Neill 2014, pcg32 XSH-RR). Every random number in the
/// renderer comes from an Rng owned by one pixel sample, chain or test, seeded from
/// explicit integers, so a render is reproducible whatever the thread count.
/// An Rng is not thread-safe; give each task its own.

#include <cstdint>
#include <ostream>

#include "mlt/core/math.h"
#include "mlt/core/vec.h"

namespace mlt {

/// SplitMix64 finaliser: a bijective 64-bit mix used to derive seeds.
constexpr uint64_t MixBits(uint64_t v) {
    v ^= v >> 31;
    v *= 0x7fb5d329728ea185ULL;
    v ^= v >> 27;
    v *= 0x81dadef4bc2dd44dULL;
    v ^= v >> 33;
    return v;
}

/// Hash of several integers, for seeds such as (seed, pixel, sample index).
inline uint64_t HashSeed(uint64_t a, uint64_t b = 0, uint64_t c = 0) {
    uint64_t h = MixBits(a + 0x9e3779b97f4a7c15ULL);
    h = MixBits(h ^ (b + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)));
    h = MixBits(h ^ (c + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)));
    return h;
}

class Rng {
public:
    /// Stream `stream` of the generator started at `seed`; different streams are
    /// statistically independent sequences.
    explicit Rng(uint64_t seed = 0, uint64_t stream = 0) { SetSequence(seed, stream); }

    void SetSequence(uint64_t seed, uint64_t stream) {
        state_ = 0;
        inc_ = (stream << 1u) | 1u;
        NextU32();
        state_ += seed;
        NextU32();
    }
    uint32_t NextU32() {
        uint64_t old = state_;
        state_ = old * 0x5851f42d4c957f2dULL + inc_;
        uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
    }
    /// Uniform float in [0, 1).
    float Uniform() { return std::min(kOneMinusEpsilon, float(NextU32()) * 0x1p-32f); }
    Vec2 Uniform2() {
        float a = Uniform();
        return {a, Uniform()};
    }
    /// Uniform integer in [0, n), n > 0 (Lemire's nearly divisionless method).
    uint32_t UniformInt(uint32_t n) {
        uint64_t m = uint64_t(NextU32()) * n;
        uint32_t l = uint32_t(m);
        if (l < n) {
            uint32_t t = (0u - n) % n;
            while (l < t) {
                m = uint64_t(NextU32()) * n;
                l = uint32_t(m);
            }
        }
        return uint32_t(m >> 32);
    }
    uint64_t State() const { return state_; }
    bool operator==(const Rng& o) const { return state_ == o.state_ && inc_ == o.inc_; }

private:
    uint64_t state_ = 0, inc_ = 1;
    friend std::ostream& operator<<(std::ostream& os, const Rng& r) {
        return os << "Rng{state=" << r.state_ << " inc=" << r.inc_ << "}";
    }
};

}  // namespace mlt
