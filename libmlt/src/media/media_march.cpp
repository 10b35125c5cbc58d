// The four propagation strategies of MediaSet (see media_set.h and docs/media.md).
#include <cmath>

#include "mlt/media/media_set.h"

namespace mlt {
namespace {

RGB ExpNeg(const RGB& tau) { return {std::exp(-tau.r), std::exp(-tau.g), std::exp(-tau.b)}; }

constexpr float kOpaqueDepth = 104;  // e^-104 is below the smallest float

/// sigma * length per channel, zero where sigma is zero (also for an infinite length).
RGB Depth(const RGB& sigma, float length) {
    RGB d;
    for (int k = 0; k < 3; ++k) d[k] = sigma[k] > 0 ? sigma[k] * length : 0.0f;
    return d;
}

float Exponential(Rng& rng) { return -std::log1p(-rng.Uniform()); }

}  // namespace

// Walks the marching segments [a, b] of all spans in order, with the coefficients of
// each segment's sample point, until `visit(a, b, point)` returns false. Constant
// spans are one exact segment. The lattice starts where the ray enters the media.
template <typename Eval, typename Visit>
static void ForEachSegment(const Ray& ray, const std::vector<MediaSet::Span>& spans,
                           float step, MarchMethod method, Rng& rng, const Eval& eval,
                           Visit&& visit) {
    const float tEntry = spans.front().t0;
    const float offset = method == MarchMethod::RandomOffset ? rng.Uniform() : 0.5f;
    for (const MediaSet::Span& s : spans) {
        if (s.constant) {
            if (!visit(s.t0, s.t1, eval(ray(0.5f * (s.t0 + s.t1)), s.mask))) return;
            continue;
        }
        for (double i = std::floor((s.t0 - tEntry) / step);; i += 1) {
            float a = std::max(s.t0, float(tEntry + i * step));
            float b = std::min(s.t1, float(tEntry + (i + 1) * step));
            if (a >= s.t1) break;
            if (b <= a) continue;
            float u = method == MarchMethod::Stratified ? rng.Uniform() : offset;
            if (!visit(a, b, eval(ray(a + u * (b - a)), s.mask))) return;
        }
    }
}

FreeFlight MediaSet::MarchFreeFlight(const Ray& ray, const std::vector<Span>& spans,
                                     float tMax, Rng& rng) const {
    // Channel c's optical depth crosses -ln(1 - u) at the sampled distance; the density
    // of the mixture over channels is the average of sigma_c T_c (balance heuristic).
    const int c = int(rng.UniformInt(3));
    const float threshold = Exponential(rng);
    FreeFlight ff;
    RGB tau(0);
    auto eval = [this](const Vec3& p, uint32_t mask) { return Evaluate(p, mask); };
    ForEachSegment(ray, spans, StepLength(ray), settings_.method, rng, eval,
                   [&](float a, float b, const MediumPoint& mp) {
                       float sc = mp.sigma_t[c];
                       if (sc > 0 && tau[c] + sc * (b - a) >= threshold) {
                           float t = Clamp(a + (threshold - tau[c]) / sc, a, b);
                           ff.scattered = true;
                           ff.t = t;
                           ff.T = ExpNeg(tau + Depth(mp.sigma_t, t - a));
                           ff.pdf = (mp.sigma_t * ff.T).Average();
                           ff.point = mp;
                           return false;
                       }
                       tau += Depth(mp.sigma_t, b - a);
                       return true;
                   });
    if (ff.scattered) {
        ff.weight = ff.pdf > 0 ? ff.T / ff.pdf : RGB(0);
        return ff;
    }
    ff.t = tMax;
    ff.T = ExpNeg(tau);
    ff.pdf = ff.T.Average();
    ff.weight = ff.pdf > 0 ? ff.T / ff.pdf : RGB(0);
    return ff;
}

RGB MediaSet::MarchTransmittance(const Ray& ray, const std::vector<Span>& spans,
                                 Rng& rng) const {
    RGB tau(0);
    auto eval = [this](const Vec3& p, uint32_t mask) { return Evaluate(p, mask); };
    ForEachSegment(ray, spans, StepLength(ray), settings_.method, rng, eval,
                   [&](float a, float b, const MediumPoint& mp) {
                       tau += Depth(mp.sigma_t, b - a);
                       return std::min(tau.r, std::min(tau.g, tau.b)) < kOpaqueDepth;
                   });
    return ExpNeg(tau);
}

// Spectral delta tracking (Kutz et al. 2017, with the average over channels as the
// collision probability): tentative collisions at the span's majorant rate; a real one
// with probability P = avg(sigma_t) / majorant, weighted 1 / (majorant P); a null one
// weighted (majorant - sigma_t) / (majorant (1 - P)) per channel (1 for grey media).
FreeFlight MediaSet::TrackFreeFlight(const Ray& ray, const std::vector<Span>& spans,
                                     float tMax, Rng& rng) const {
    FreeFlight ff;
    ff.pdf = 0;  // not available in closed form for tracking
    RGB w(1);
    for (const Span& s : spans) {
        if (s.majorant <= 0) continue;
        for (float t = s.t0;;) {
            t += Exponential(rng) / s.majorant;
            if (t >= s.t1) break;
            MediumPoint mp = Evaluate(ray(t), s.mask);
            float pReal = std::min(1.0f, mp.sigma_t.Average() / s.majorant);
            if (rng.Uniform() < pReal) {
                ff.scattered = true;
                ff.t = t;
                ff.weight = w / (s.majorant * pReal);
                ff.point = mp;
                return ff;
            }
            RGB sigmaN = RGB(s.majorant) - mp.sigma_t;
            for (int k = 0; k < 3; ++k) sigmaN[k] = std::max(0.0f, sigmaN[k]);
            w *= sigmaN / (s.majorant * (1 - pReal));
        }
    }
    ff.t = tMax;
    ff.weight = w;
    return ff;
}

// Ratio tracking (Novak et al. 2014): the product of null-collision probabilities at
// tentative collisions; constant spans exactly; Russian roulette once it is small.
RGB MediaSet::RatioTrackTransmittance(const Ray& ray, const std::vector<Span>& spans,
                                      Rng& rng) const {
    RGB T(1);
    for (const Span& s : spans) {
        if (s.majorant <= 0) continue;
        if (s.constant) {
            T *= ExpNeg(Depth(Evaluate(ray(0.5f * (s.t0 + s.t1)), s.mask).sigma_t, s.t1 - s.t0));
            continue;
        }
        for (float t = s.t0;;) {
            t += Exponential(rng) / s.majorant;
            if (t >= s.t1) break;
            RGB sigmaT = Evaluate(ray(t), s.mask).sigma_t;
            for (int k = 0; k < 3; ++k) T[k] *= std::max(0.0f, 1 - sigmaT[k] / s.majorant);
            if (T.MaxComponent() < 0.1f) {
                if (rng.Uniform() < 0.5f) return RGB(0);
                T *= 2.0f;
            }
        }
    }
    return T;
}

}  // namespace mlt
