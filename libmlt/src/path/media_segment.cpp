#include "mlt/path/media_segment.h"

#include "mlt/core/math.h"

namespace mlt {
namespace {

/// The majorants' optical depth at which an equiangular segment ends: beyond it the
/// transmittance from the segment's start is below e^-4 = 1.8%, and free flights
/// sample the rest well. In a dense cloud this keeps the segment to the cloud's skin,
/// which subtends a small angle at a light outside it (no equiangular sample, no
/// extra shadow ray); thin fog is never cut.
constexpr float kEquiangularDepth = 4;

/// The tangent of the smallest angle, pi / 4, a segment must subtend at a light point
/// for equiangular sampling towards it (EquiangularSpanAtLeast): below it free flight
/// does as well, without the extra shadow ray (measured with pt on fog-room at 64 spp:
/// spans of 0, pi/8, pi/4 and pi/3 give relative errors of 0.075 to 0.085, against
/// 0.147 without equiangular sampling; the larger spans cost less time). A strategy may
/// be switched off anywhere, if its weights and those of its competitors agree on
/// where: they all test the span of the same (segment, light point).
constexpr double kTanMinEquiangularSpan = 1;

}  // namespace

bool IsEquiangularTarget(const Scene& scene, const Light& light) {
    if (!scene.HasMedia() || light.IsInfinite()) return false;
    const AABB world = scene.Bounds(), own = light.Bounds();
    if (world.IsEmpty() || own.IsEmpty()) return !own.IsEmpty();
    return Length(own.Extent()) <= 0.25f * Length(world.Extent());
}

EquiangularTargets::EquiangularTargets(const Scene& scene, const CellMedia* cells) {
    for (const auto& l : scene.Lights()) {
        lights_.push_back(l.get());
        targets_.push_back(IsEquiangularTarget(scene, *l));
        any_ = any_ || targets_.back();
    }
    if (!any_) return;
    for (const MediumPtr& m : scene.Media().Media()) mediaBounds_.Expand(m->Bounds());
    if (!cells) own_.emplace(scene.Media(), scene.Render().marcher.step);
    cells_ = cells;
}

MediaSegment::MediaSegment(const Scene& scene, const EquiangularTargets& targets,
                           const Ray& ray, float tMax)
    : ray_(ray), media_(&scene.Media()), targets_(&targets), tMax_(tMax) {
    Ray clipped = ray;
    clipped.tMax = tMax;
    inBounds_ = targets.Any() && targets.MediaBounds().Intersect(clipped, &a0_, &b0_);
}

const std::optional<std::pair<float, float>>& MediaSegment::Extent() const {
    if (!found_) {
        found_ = true;
        if (inBounds_) extent_ = FindExtent();
    }
    return extent_;
}

std::optional<std::pair<float, float>> MediaSegment::FindExtent() const {
    thread_local std::vector<MediaSet::Span> spans;
    media_->CollectSpans(ray_, tMax_, &spans);
    if (spans.empty()) return std::nullopt;
    float depth = 0, b = spans.back().t1;
    for (const MediaSet::Span& sp : spans) {
        const float d = sp.majorant > 0 ? sp.majorant * (sp.t1 - sp.t0) : 0.0f;
        if (depth + d >= kEquiangularDepth) {
            b = sp.t0 + (kEquiangularDepth - depth) / sp.majorant;
            break;
        }
        depth += d;
    }
    return std::make_pair(spans.front().t0, b);
}

/// The span of the bound is tested first: it is at least the segment's, and needs no
/// DDA. Then the segment is cut to the part the light can light (a spot's cone:
/// Light::LitInterval; Kulla and Fajardo 2012, sec. 4.1): free flight seldom lands in
/// the short chord of a narrow cone near its apex, where the light is brightest. (The
/// span is the whole segment's: a chord of a cone of half-angle alpha subtends at most
/// about 2 alpha, which would switch narrow spots off.)
std::optional<Equiangular> FindEquiangular(const MediaSegment& seg, int lightIndex,
                                           const Vec3& y) {
    float a0, b0;
    const EquiangularTargets& targets = seg.Targets();
    const bool light = lightIndex >= 0;
    if (!targets.Any() || (light && !targets.IsTarget(lightIndex)) ||
        !seg.Bound(&a0, &b0) ||
        !EquiangularSpanAtLeast({seg.GetRay(), a0, b0, y}, kTanMinEquiangularSpan))
        return std::nullopt;
    const std::optional<std::pair<float, float>>& extent = seg.Extent();
    if (!extent) return std::nullopt;
    EquiangularSegment es{seg.GetRay(), extent->first, extent->second, y};
    if (!EquiangularSpanAtLeast(es, kTanMinEquiangularSpan) ||
        (light && !targets.LightAt(lightIndex).LitInterval(seg.GetRay(), &es.a, &es.b)))
        return std::nullopt;
    return Equiangular::For(es);
}

std::optional<Equiangular> MediaSegment::Towards(int lightIndex, const Vec3& y) const {
    if (last_.light != lightIndex || !(last_.y == y))
        last_ = {lightIndex, y, FindEquiangular(*this, lightIndex, y)};
    return last_.strategy;
}

double MediaSegment::FreeFlightDensity(float t) const {
    const CellMedia& cells = targets_->Cells();
    const RGB T = Exp(cells.OpticalDepth(ray_, t) * -1.0f);
    return double((cells.At(ray_(t)).sigma_t * T).Average());
}

MediaSegment::Shares MediaSegment::SharesAt(int lightIndex, const Vec3& y,
                                            float t) const {
    const std::optional<Equiangular> es = Towards(lightIndex, y);
    const double pe = es ? es->Pdf(t) : 0.0;
    if (!(pe > 0)) return {};
    const double pf = FreeFlightDensity(t), sum = Sqr(pe) + Sqr(pf);
    return {Sqr(pf) / sum, Sqr(pe) / sum};
}

}  // namespace mlt
