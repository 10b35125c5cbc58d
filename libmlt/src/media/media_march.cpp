// The four propagation strategies of MediaSet (see media_set.h and docs/media.md).
#include <cmath>

#include "mlt/media/media_set.h"
#include "optical_depth.h"

namespace mlt {
namespace {

using optical::Depth;
using optical::ExpNeg;
using optical::kOpaqueDepth;

float Exponential(Rng& rng) { return -std::log1p(-rng.Uniform()); }

/// Just below -ln(MediaSet::kTransmittanceRoulette) = 2.995732: an optical depth at most
/// this has exp(-depth) > 0.05 however exp rounds, so the test needs no exp a step
/// (with one, media_bench section 3 had the marcher at 75% of a bare OpenVDB march,
/// against 91 to 93% before the roulette).
constexpr float kRouletteDepth = 2.9957f;

}  // namespace

// Walks the marching segments [a, b] of all spans in order, with each segment's sample
// point x and sigma_t there, until `visit(a, b, x, sigma_t, mask, marched)` returns
// false. Constant spans are one exact segment (marched false). The lattice starts
// where the ray enters the media; its random offset is drawn at the first marched span
// (none for a ray through homogeneous media only).
template <typename SigmaT, typename Visit>
static void ForEachSegment(const Ray& ray, const std::vector<MediaSet::Span>& spans,
                           float step, MarchMethod method, Rng& rng,
                           const SigmaT& sigmaAt, Visit&& visit) {
    const float tEntry = spans.front().t0;
    float offset = -1;
    for (size_t k = 0; k < spans.size(); ++k) {
        const MediaSet::Span& s = spans[k];
        if (s.constant) {
            float x = 0.5f * (s.t0 + s.t1);
            if (!visit(s.t0, s.t1, x, sigmaAt(ray(x), s.mask), s.mask, false)) return;
            continue;
        }
        if (offset < 0)
            offset = method == MarchMethod::RandomOffset ? rng.Uniform() : 0.5f;
        // Marching needs no majorants: touching spans of the same media are one run, so
        // that span ends (one per macro cell) do not split segments.
        float t1 = s.t1;
        while (k + 1 < spans.size() && !spans[k + 1].constant &&
               spans[k + 1].mask == s.mask && spans[k + 1].t0 <= t1)
            t1 = spans[++k].t1;
        for (double i = std::floor((s.t0 - tEntry) / step);; i += 1) {
            float a = std::max(s.t0, float(tEntry + i * step));
            float b = std::min(t1, float(tEntry + (i + 1) * step));
            if (a >= t1) break;
            if (b <= a) continue;
            float u = method == MarchMethod::Stratified ? rng.Uniform() : offset;
            float x = a + u * (b - a);
            if (!visit(a, b, x, sigmaAt(ray(x), s.mask), s.mask, true)) return;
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
    auto sigmaAt = [this](const Vec3& p, uint32_t mask) { return SigmaT(p, mask); };
    ForEachSegment(
        ray, spans, StepLength(ray), settings_.method, rng, sigmaAt,
        [&](float a, float b, float x, const RGB& sigma_t, uint32_t mask, bool) {
            float sc = sigma_t[c];
            if (sc > 0 && tau[c] + sc * (b - a) >= threshold) {
                float t = Clamp(a + (threshold - tau[c]) / sc, a, b);
                ff.scattered = true;
                ff.t = t;
                ff.T = ExpNeg(tau + Depth(sigma_t, t - a));
                ff.pdf = (sigma_t * ff.T).Average();
                // The segment's coefficients, from its sample point.
                ff.point = Evaluate(ray(x), mask);
                return false;
            }
            tau += Depth(sigma_t, b - a);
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

// Russian roulette on the marched transmittance (not on a homogeneous span's exact
// one): once w exp(-min tau) is below kTransmittanceRoulette, the walk goes on with
// probability p = w exp(-min tau) / kTransmittanceRoulette and w /= p, else returns 0;
// E[w exp(-tau)] is unchanged. On cloud-box 45% of a shadow ray's steps came after
// exp(-tau) < 0.05, where a step's light is at most a twentieth of an open one's.
RGB MediaSet::MarchTransmittance(const Ray& ray, const std::vector<Span>& spans,
                                 Rng& rng) const {
    // tau less ln w: the estimate is exp(-(tau - ln w)), w the roulette's weight, in
    // logs so that w cannot overflow.
    RGB tau(0);
    float logW = 0;
    bool killed = false;
    auto sigmaAt = [this](const Vec3& p, uint32_t mask) { return SigmaT(p, mask); };
    ForEachSegment(
        ray, spans, StepLength(ray), settings_.method, rng, sigmaAt,
        [&](float a, float b, float, const RGB& sigma_t, uint32_t, bool marched) {
            tau += Depth(sigma_t, b - a);
            const float least = std::min(tau.r, std::min(tau.g, tau.b)) - logW;
            if (least >= kOpaqueDepth) return false;
            if (!marched) return true;
            if (least <= kRouletteDepth) return true;  // T >= 0.05, no exp a step
            const float T = std::exp(-least);
            if (T >= kTransmittanceRoulette) return true;
            const float p = T / kTransmittanceRoulette;
            if (rng.Uniform() >= p) {
                killed = true;
                return false;
            }
            logW -= std::log(p);
            return true;
        });
    return killed ? RGB(0) : ExpNeg(tau - RGB(logW));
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
            RGB sigma_t = SigmaT(ray(t), s.mask);
            float pReal = std::min(1.0f, sigma_t.Average() / s.majorant);
            if (rng.Uniform() < pReal) {
                ff.scattered = true;
                ff.t = t;
                ff.weight = w / (s.majorant * pReal);
                ff.point = Evaluate(ray(t), s.mask);
                return ff;
            }
            RGB sigmaN = RGB(s.majorant) - sigma_t;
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
            T *= ExpNeg(Depth(SigmaT(ray(0.5f * (s.t0 + s.t1)), s.mask), s.t1 - s.t0));
            continue;
        }
        for (float t = s.t0;;) {
            t += Exponential(rng) / s.majorant;
            if (t >= s.t1) break;
            RGB sigmaT = SigmaT(ray(t), s.mask);
            for (int k = 0; k < 3; ++k)
                T[k] *= std::max(0.0f, 1 - sigmaT[k] / s.majorant);
            if (T.MaxComponent() < 0.1f) {
                if (rng.Uniform() < 0.5f) return RGB(0);
                T *= 2.0f;
            }
        }
    }
    return T;
}

}  // namespace mlt
