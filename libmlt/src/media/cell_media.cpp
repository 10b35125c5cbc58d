#include "mlt/media/cell_media.h"

#include <algorithm>
#include <cmath>

#include "mlt/core/error.h"
#include "optical_depth.h"

namespace mlt {

using optical::Depth;
using optical::ExpNeg;
using optical::kOpaqueDepth;

CellMedia::CellMedia(const MediaSet& media, float stepVoxels)
    : set_(media), h_(kInfinity) {
    MLT_CHECK(stepVoxels > 0);
    for (const MediumPtr& m : media.Media())
        if (!m->IsHomogeneous()) h_ = std::min(h_, stepVoxels * m->VoxelSize());
}

Vec3 CellMedia::CellCentre(const Vec3& p) const {
    double h = h_;
    auto c = [h](float x) { return float((std::floor(double(x) / h) + 0.5) * h); };
    return Vec3(c(p.x), c(p.y), c(p.z));
}

MediumPoint CellMedia::At(const Vec3& p) const {
    return set_.Evaluate(p, std::isfinite(h_) ? CellCentre(p) : p, set_.MaskAt(p));
}

// The spans of MediaSet::CollectSpans, each one piece where only homogeneous media are
// present (in closed form), else cut into the cells of the lattice that it crosses.
void CellMedia::ForEachPiece(const Ray& ray, float tMax,
                             const std::function<bool(const Piece&)>& visit) const {
    thread_local std::vector<MediaSet::Span> spans;
    set_.CollectSpans(ray, tMax, &spans);
    const double o[3] = {ray.o.x, ray.o.y, ray.o.z}, d[3] = {ray.d.x, ray.d.y, ray.d.z};
    const double h = h_;
    for (const MediaSet::Span& s : spans) {
        if (s.constant) {
            Vec3 mid = ray(std::isfinite(s.t1) ? 0.5f * (s.t0 + s.t1) : s.t0 + 1);
            RGB sigma = set_.SigmaT(mid, mid, s.mask);
            if (!sigma.IsBlack() && !visit({s.t0, s.t1, sigma, mid})) return;
            continue;
        }
        bool more = optical::ForEachLatticeCell(
            o, d, s.t0, s.t1, h, [&](double t0, double t1, const long long* cell) {
                Vec3 centre(float((double(cell[0]) + 0.5) * h),
                            float((double(cell[1]) + 0.5) * h),
                            float((double(cell[2]) + 0.5) * h));
                Piece p{float(t0), float(t1), RGB(0), centre};
                p.sigma_t = set_.SigmaT(ray(0.5f * (p.t0 + p.t1)), centre, s.mask);
                return p.sigma_t.IsBlack() || visit(p);
            });
        if (!more) return;
    }
}

void CellMedia::Pieces(const Ray& ray, float tMax, std::vector<Piece>* out) const {
    out->clear();
    ForEachPiece(ray, tMax, [out](const Piece& p) {
        out->push_back(p);
        return true;
    });
}

RGB CellMedia::OpticalDepth(const Ray& ray, float tMax) const {
    RGB tau(0);
    if (Empty()) return tau;
    ForEachPiece(ray, tMax, [&](const Piece& p) {
        tau += Depth(p.sigma_t, p.t1 - p.t0);
        return std::min(tau.r, std::min(tau.g, tau.b)) <= kOpaqueDepth;
    });
    return tau;
}

RGB CellMedia::Transmittance(const Vec3& a, const Vec3& b) const {
    if (Empty()) return RGB(1);
    // From the lexicographically smaller end, so that the result is exactly symmetric.
    const bool swap =
        a.x > b.x || (a.x == b.x && (a.y > b.y || (a.y == b.y && a.z > b.z)));
    const Vec3& o = swap ? b : a;
    Vec3 d = (swap ? a : b) - o;
    float dist = Length(d);
    if (!(dist > 0)) return RGB(1);
    return ExpNeg(OpticalDepth(Ray(o, d / dist), dist));
}

RGB CellMedia::TransmittanceToInfinity(const Vec3& a, const Vec3& w) const {
    if (Empty()) return RGB(1);
    return ExpNeg(OpticalDepth(Ray(a, w), kInfinity));
}

CellFlight CellMedia::SampleFreeFlight(const Ray& ray, float tMax, float uChannel,
                                       float uDistance, const RGB& prefixDepth) const {
    CellFlight ff;
    ff.t = tMax;
    if (Empty()) return ff;
    const int c = std::min(2, int(uChannel * 3));
    const float threshold = -std::log1p(-uDistance);
    if (threshold < prefixDepth[c]) {  // collided before the origin
        ff.T = ExpNeg(prefixDepth);
        ff.pdf = 0;
        return ff;
    }
    RGB tau = prefixDepth;
    ForEachPiece(ray, tMax, [&](const Piece& p) {
        float sc = p.sigma_t[c];
        if (sc > 0 && tau[c] + sc * (p.t1 - p.t0) >= threshold) {
            float t = Clamp(p.t0 + (threshold - tau[c]) / sc, p.t0, p.t1);
            ff.scattered = true;
            ff.t = t;
            ff.T = ExpNeg(tau + Depth(p.sigma_t, t - p.t0));
            // The coefficients of the piece's cell (homogeneous media at the point).
            Vec3 x = ray(t);
            ff.mp = set_.Evaluate(x, p.cellCentre, set_.MaskAt(x));
            ff.pdf = double((ff.mp.sigma_t * ff.T).Average());
            return false;
        }
        tau += Depth(p.sigma_t, p.t1 - p.t0);
        return true;
    });
    if (ff.scattered) return ff;
    ff.T = ExpNeg(tau);
    ff.pdf = double(ff.T.Average());
    return ff;
}

}  // namespace mlt
