#include "mlt/media/media_set.h"

#include <algorithm>

#include "mlt/core/error.h"

namespace mlt {
namespace {

/// Per-thread span list, reused across rays to keep the hot path free of allocations.
std::vector<MediaSet::Span>& ScratchSpans() {
    thread_local std::vector<MediaSet::Span> spans;
    return spans;
}

}  // namespace

bool ParseMarchMethod(const std::string& name, MarchMethod* m) {
    if (name == "equidistant")
        *m = MarchMethod::Equidistant;
    else if (name == "stratified")
        *m = MarchMethod::Stratified;
    else if (name == "random_offset")
        *m = MarchMethod::RandomOffset;
    else if (name == "delta")
        *m = MarchMethod::Delta;
    else
        return false;
    return true;
}

std::string ToString(MarchMethod m) {
    switch (m) {
        case MarchMethod::Equidistant:
            return "equidistant";
        case MarchMethod::Stratified:
            return "stratified";
        case MarchMethod::RandomOffset:
            return "random_offset";
        default:
            return "delta";
    }
}

MediaSet::MediaSet(std::vector<MediumPtr> media, const MarchSettings& settings)
    : media_(std::move(media)), settings_(settings) {
    MLT_CHECK(media_.size() <= 32);  // span masks are 32 bits
    for (const MediumPtr& m : media_) {
        minVoxel_ = std::min(minVoxel_, m->VoxelSize());
        anyEmits_ = anyEmits_ || m->Emits();
        if (m->IsHomogeneous()) homogeneous_ |= 1u << (&m - media_.data());
    }
    if (media_.size() == 1 && media_[0]->IsHomogeneous()) {
        const AABB b = media_[0]->Bounds();
        const bool unbounded = std::isinf(b.lo.x) && std::isinf(b.lo.y) &&
                               std::isinf(b.lo.z) && std::isinf(b.hi.x) &&
                               std::isinf(b.hi.y) && std::isinf(b.hi.z);
        if (unbounded) fill_ = media_[0]->At(Vec3(0));
    }
}

void MediumPoint::Add(int i, const MediumCoefficients& c) {
    sigma_t += c.SigmaT();
    Le += c.Le;
    if (!c.sigma_s.IsBlack() && count < kMaxMedia) {
        medium[count] = i;
        sigma_s[count++] = c.sigma_s;
    }
}

MediumPoint MediaSet::Evaluate(const Vec3& p, const Vec3& gridPoint,
                               uint32_t mask) const {
    MediumPoint mp;
    if (fill_ && mask == 1u) {
        mp.Add(0, *fill_);
        return mp;
    }
    for (uint32_t bits = mask; bits; bits &= bits - 1) {
        int i = __builtin_ctz(bits);
        mp.Add(i, media_[i]->At(PointFor(i, p, gridPoint)));
    }
    return mp;
}

RGB MediaSet::SigmaT(const Vec3& p, uint32_t mask) const {
    if (fill_ && mask == 1u) return fill_->SigmaT();
    if (mask == 1u) return media_[0]->At(p).SigmaT();
    RGB sigma_t(0);
    for (uint32_t bits = mask; bits; bits &= bits - 1)
        sigma_t += media_[__builtin_ctz(bits)]->At(p).SigmaT();
    return sigma_t;
}

RGB MediaSet::SigmaT(const Vec3& p, const Vec3& gridPoint, uint32_t mask) const {
    RGB sigma_t(0);
    for (uint32_t bits = mask; bits; bits &= bits - 1) {
        int i = __builtin_ctz(bits);
        sigma_t += media_[i]->At(PointFor(i, p, gridPoint)).SigmaT();
    }
    return sigma_t;
}

uint32_t MediaSet::MaskAt(const Vec3& p) const {
    if (fill_) return 1u;
    uint32_t mask = 0;
    for (size_t i = 0; i < media_.size(); ++i)
        if (media_[i]->Bounds().Contains(p)) mask |= 1u << i;
    return mask;
}

MediumPoint MediaSet::At(const Vec3& p) const { return Evaluate(p, MaskAt(p)); }

// Spans of all media, made disjoint: a sweep over the span end points in which each
// piece carries the media covering it and the sum of their majorants.
void MediaSet::CollectSpans(const Ray& ray, float tMax, std::vector<Span>* out) const {
    out->clear();
    if (fill_) {  // what HomogeneousMedium::AppendSpans gives, without the call
        if (tMax > 0) out->push_back({0, tMax, fill_->SigmaT().MaxComponent(), true, 1u});
        return;
    }
    thread_local std::vector<MediumSpan> raw;
    if (media_.size() == 1) {
        raw.clear();
        media_[0]->AppendSpans(ray, 0, tMax, &raw);
        for (const MediumSpan& s : raw)
            out->push_back({s.t0, s.t1, s.majorant, s.constant, 1u});
        return;
    }
    struct Edge {
        float t;
        int medium;
        int spanIndex;
        bool start;
    };
    thread_local std::vector<Edge> edges;
    thread_local std::vector<MediumSpan> all;
    edges.clear();
    all.clear();
    for (size_t m = 0; m < media_.size(); ++m) {
        raw.clear();
        media_[m]->AppendSpans(ray, 0, tMax, &raw);
        for (const MediumSpan& s : raw) {
            edges.push_back({s.t0, int(m), int(all.size()), true});
            edges.push_back({s.t1, int(m), int(all.size()), false});
            all.push_back(s);
        }
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
        return a.t < b.t || (a.t == b.t && !a.start && b.start);
    });
    int active[32];
    std::fill(active, active + 32, -1);
    uint32_t mask = 0;
    for (size_t e = 0; e + 1 <= edges.size(); ++e) {
        const Edge& ed = edges[e];
        if (ed.start) {
            active[ed.medium] = ed.spanIndex;
            mask |= 1u << ed.medium;
        } else {
            active[ed.medium] = -1;
            mask &= ~(1u << ed.medium);
        }
        if (e + 1 == edges.size() || mask == 0) continue;
        float t0 = ed.t, t1 = edges[e + 1].t;
        if (t1 <= t0) continue;
        Span s{t0, t1, 0, true, mask};
        for (uint32_t bits = mask; bits; bits &= bits - 1) {
            const MediumSpan& ms = all[active[__builtin_ctz(bits)]];
            s.majorant += ms.majorant;
            s.constant = s.constant && ms.constant;
        }
        out->push_back(s);
    }
}

RGB MediaSet::ScatterEval(const MediumPoint& mp, const Vec3& wo, const Vec3& wi) const {
    RGB f(0);
    for (int i = 0; i < mp.count; ++i)
        f += mp.sigma_s[i] * media_[mp.medium[i]]->Phase().Eval(wo, wi);
    return f;
}

float MediaSet::ScatterPdf(const MediumPoint& mp, const Vec3& wo, const Vec3& wi) const {
    if (mp.count == 1) return media_[mp.medium[0]]->Phase().Pdf(wo, wi);
    float total = 0, pdf = 0;
    for (int i = 0; i < mp.count; ++i) {
        float w = mp.sigma_s[i].Average();
        total += w;
        pdf += w * media_[mp.medium[i]]->Phase().Pdf(wo, wi);
    }
    return total > 0 ? pdf / total : 0;
}

std::optional<MediumScatter> MediaSet::SampleScatter(const MediumPoint& mp,
                                                     const Vec3& wo, float uc,
                                                     Vec2 u) const {
    if (mp.count == 0) return std::nullopt;
    int chosen = 0;
    if (mp.count > 1) {
        float total = 0;
        for (int i = 0; i < mp.count; ++i) total += mp.sigma_s[i].Average();
        float target = uc * total, acc = 0;
        for (chosen = 0; chosen < mp.count - 1; ++chosen) {
            acc += mp.sigma_s[chosen].Average();
            if (target < acc) break;
        }
    }
    std::optional<PhaseSample> ps = media_[mp.medium[chosen]]->Phase().Sample(wo, u);
    if (!ps) return std::nullopt;
    MediumScatter s;
    s.wi = ps->wi;
    s.f = mp.count == 1 ? mp.sigma_s[0] * ps->p : ScatterEval(mp, wo, ps->wi);
    s.pdf = mp.count == 1 ? ps->pdf : ScatterPdf(mp, wo, ps->wi);
    if (!(s.pdf > 0)) return std::nullopt;
    return s;
}

float MediaSet::StepLength(const Ray& ray) const {
    float growth = 1 + settings_.stepGrowth * Distance(ray.o, settings_.eye);
    return settings_.stepVoxels * minVoxel_ * growth;
}

FreeFlight MediaSet::SampleFreeFlight(const Ray& ray, float tMax, Rng& rng) const {
    std::vector<Span>& spans = ScratchSpans();
    CollectSpans(ray, tMax, &spans);
    if (spans.empty()) {
        FreeFlight ff;
        ff.t = tMax;
        return ff;
    }
    if (settings_.method == MarchMethod::Delta)
        return TrackFreeFlight(ray, spans, tMax, rng);
    return MarchFreeFlight(ray, spans, tMax, rng);
}

RGB MediaSet::Transmittance(const Ray& ray, float tMax, Rng& rng) const {
    std::vector<Span>& spans = ScratchSpans();
    CollectSpans(ray, tMax, &spans);
    if (spans.empty()) return RGB(1);
    if (settings_.method == MarchMethod::Delta)
        return RatioTrackTransmittance(ray, spans, rng);
    return MarchTransmittance(ray, spans, rng);
}

}  // namespace mlt
