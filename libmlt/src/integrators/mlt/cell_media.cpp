#include "mlt/integrators/mlt/cell_media.h"

#include <algorithm>
#include <cmath>

#include "mlt/core/error.h"

namespace mlt {
namespace {

constexpr float kOpaqueDepth = 104;  // e^-104 is below the smallest float

RGB ExpNeg(const RGB& tau) {
    return {std::exp(-tau.r), std::exp(-tau.g), std::exp(-tau.b)};
}

/// sigma * length per channel, zero where sigma is zero (also for an infinite length).
RGB Depth(const RGB& sigma, float length) {
    RGB d;
    for (int k = 0; k < 3; ++k) d[k] = sigma[k] > 0 ? sigma[k] * length : 0.0f;
    return d;
}

/// Adds medium `i`'s coefficients to a medium point (as MediaSet::Evaluate does).
void AddCoefficients(int i, const MediumCoefficients& c, MediumPoint* mp) {
    mp->sigma_t += c.SigmaT();
    mp->Le += c.Le;
    if (!c.sigma_s.IsBlack() && mp->count < MediumPoint::kMaxMedia) {
        mp->medium[mp->count] = i;
        mp->sigma_s[mp->count++] = c.sigma_s;
    }
}

/// Visits the cells of a lattice of spacing h crossed by ray(t), t in [a, b]
/// (Amanatides and Woo's DDA), as visit(t0, t1, cell centre).
template <typename Visit>
bool ForEachCell(const Ray& ray, float a, float b, double h, Visit&& visit) {
    double o[3] = {ray.o.x, ray.o.y, ray.o.z}, d[3] = {ray.d.x, ray.d.y, ray.d.z};
    long long cell[3];
    double tNext[3], tDelta[3];
    int step[3];
    for (int i = 0; i < 3; ++i) {
        double p = o[i] + d[i] * a;
        cell[i] = (long long)std::floor(p / h);
        step[i] = d[i] > 0 ? 1 : (d[i] < 0 ? -1 : 0);
        tDelta[i] = step[i] ? h / std::abs(d[i]) : INFINITY;
        double boundary = (double(cell[i]) + (step[i] > 0 ? 1 : 0)) * h;
        tNext[i] = step[i] ? (boundary - o[i]) / d[i] : INFINITY;
    }
    double t = a;
    while (t < b) {
        int axis = tNext[0] < tNext[1] ? (tNext[0] < tNext[2] ? 0 : 2)
                                       : (tNext[1] < tNext[2] ? 1 : 2);
        double tExit = std::min(tNext[axis], double(b));
        if (tExit > t) {
            Vec3 centre(float((double(cell[0]) + 0.5) * h),
                        float((double(cell[1]) + 0.5) * h),
                        float((double(cell[2]) + 0.5) * h));
            if (!visit(float(t), float(tExit), centre)) return false;
            t = tExit;
        }
        cell[axis] += step[axis];
        tNext[axis] += tDelta[axis];
    }
    return true;
}

}  // namespace

CellMedia::CellMedia(const MediaSet& media, float stepVoxels)
    : set_(&media), media_(media.Media()), h_(kInfinity) {
    MLT_CHECK(stepVoxels > 0);
    for (const MediumPtr& m : media_)
        if (!m->IsHomogeneous()) h_ = std::min(h_, stepVoxels * m->VoxelSize());
}

Vec3 CellMedia::CellCentre(const Vec3& p) const {
    double h = h_;
    auto c = [h](float x) { return float((std::floor(double(x) / h) + 0.5) * h); };
    return Vec3(c(p.x), c(p.y), c(p.z));
}

MediumPoint CellMedia::At(const Vec3& p) const {
    MediumPoint mp;
    const Vec3 centre = std::isfinite(h_) ? CellCentre(p) : p;
    for (size_t i = 0; i < media_.size(); ++i) {
        const Medium& m = *media_[i];
        if (!m.Bounds().Contains(p)) continue;
        AddCoefficients(int(i), m.At(m.IsHomogeneous() ? p : centre), &mp);
    }
    return mp;
}

bool CellMedia::VisitMediumPieces(size_t m, const Ray& ray, float tMax,
                                  const std::function<bool(const Piece&)>& visit) const {
    thread_local std::vector<MediumSpan> spans;  // visit must not re-enter
    spans.clear();
    const Medium& medium = *media_[m];
    medium.AppendSpans(ray, 0, tMax, &spans);
    for (const MediumSpan& s : spans) {
        if (medium.IsHomogeneous()) {
            Vec3 mid = ray(std::isfinite(s.t1) ? 0.5f * (s.t0 + s.t1) : s.t0 + 1);
            RGB sigma = medium.At(mid).SigmaT();
            if (!sigma.IsBlack() && !visit({s.t0, s.t1, sigma, mid})) return false;
            continue;
        }
        bool more =
            ForEachCell(ray, s.t0, s.t1, h_, [&](float t0, float t1, const Vec3& c) {
                RGB sigma = medium.At(c).SigmaT();
                return sigma.IsBlack() || visit({t0, t1, sigma, c});
            });
        if (!more) return false;
    }
    return true;
}

void CellMedia::ForEachPiece(const Ray& ray, float tMax,
                             const std::function<bool(const Piece&)>& visit) const {
    if (media_.size() == 1) {
        VisitMediumPieces(0, ray, tMax, visit);
        return;
    }
    std::vector<Piece> pieces;
    Pieces(ray, tMax, &pieces);
    for (const Piece& p : pieces)
        if (!visit(p)) return;
}

void CellMedia::Pieces(const Ray& ray, float tMax, std::vector<Piece>* out) const {
    out->clear();
    auto append = [](std::vector<Piece>* list) {
        return [list](const Piece& p) {
            list->push_back(p);
            return true;
        };
    };
    if (media_.size() == 1) {
        VisitMediumPieces(0, ray, tMax, append(out));
        return;
    }
    // Several media: the pieces of each, then their common refinement with summed
    // coefficients (grids share one lattice, so a refined piece lies in one cell).
    std::vector<std::vector<Piece>> each(media_.size());
    std::vector<float> cuts;
    for (size_t m = 0; m < media_.size(); ++m) {
        VisitMediumPieces(m, ray, tMax, append(&each[m]));
        for (const Piece& p : each[m]) cuts.insert(cuts.end(), {p.t0, p.t1});
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    std::vector<size_t> next(media_.size(), 0);
    for (size_t c = 0; c + 1 < cuts.size(); ++c) {
        Piece piece{cuts[c], cuts[c + 1], RGB(0), ray(0.5f * (cuts[c] + cuts[c + 1]))};
        for (size_t m = 0; m < media_.size(); ++m) {
            std::vector<Piece>& list = each[m];
            while (next[m] < list.size() && list[next[m]].t1 <= piece.t0) ++next[m];
            if (next[m] < list.size() && list[next[m]].t0 <= piece.t0) {
                piece.sigma_t += list[next[m]].sigma_t;
                if (!media_[m]->IsHomogeneous())
                    piece.cellCentre = list[next[m]].cellCentre;
            }
        }
        if (!piece.sigma_t.IsBlack()) out->push_back(piece);
    }
}

RGB CellMedia::OpticalDepth(const Ray& ray, float tMax) const {
    RGB tau(0);
    if (media_.empty()) return tau;
    ForEachPiece(ray, tMax, [&](const Piece& p) {
        tau += Depth(p.sigma_t, p.t1 - p.t0);
        return std::min(tau.r, std::min(tau.g, tau.b)) <= kOpaqueDepth;
    });
    return tau;
}

RGB CellMedia::Transmittance(const Vec3& a, const Vec3& b) const {
    if (media_.empty()) return RGB(1);
    Vec3 d = b - a;
    float dist = Length(d);
    if (!(dist > 0)) return RGB(1);
    return ExpNeg(OpticalDepth(Ray(a, d / dist), dist));
}

RGB CellMedia::TransmittanceToInfinity(const Vec3& a, const Vec3& w) const {
    if (media_.empty()) return RGB(1);
    return ExpNeg(OpticalDepth(Ray(a, w), kInfinity));
}

CellFlight CellMedia::SampleFreeFlight(const Ray& ray, float tMax, float uChannel,
                                       float uDistance, const RGB& prefixDepth) const {
    CellFlight ff;
    ff.t = tMax;
    if (media_.empty()) return ff;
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
            for (size_t i = 0; i < media_.size(); ++i) {
                const Medium& m = *media_[i];
                if (media_.size() > 1 && !m.Bounds().Contains(x)) continue;
                AddCoefficients(int(i), m.At(m.IsHomogeneous() ? x : p.cellCentre),
                                &ff.mp);
            }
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
