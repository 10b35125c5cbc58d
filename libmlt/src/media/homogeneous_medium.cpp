#include "mlt/media/homogeneous_medium.h"

#include <sstream>

namespace mlt {

HomogeneousMedium::HomogeneousMedium(const RGB& sigma_a, const RGB& sigma_s,
                                     const RGB& Le, PhasePtr phase,
                                     std::optional<AABB> box, const Transform& toWorld)
    : c_{sigma_a, sigma_s, Le},
      phase_(std::move(phase)),
      box_(box),
      objectFromWorld_(toWorld.Inverse()) {
    if (!box_) {
        worldBounds_ = AABB(Vec3(-kInfinity), Vec3(kInfinity));
        return;
    }
    for (int i = 0; i < 8; ++i) {
        Vec3 corner((i & 1) ? box_->hi.x : box_->lo.x, (i & 2) ? box_->hi.y : box_->lo.y,
                    (i & 4) ? box_->hi.z : box_->lo.z);
        worldBounds_.Expand(toWorld.ApplyPoint(corner));
    }
}

MediumCoefficients HomogeneousMedium::At(const Vec3& p) const {
    if (box_ && !box_->Contains(objectFromWorld_.ApplyPoint(p))) return {};
    return c_;
}

void HomogeneousMedium::AppendSpans(const Ray& ray, float tMin, float tMax,
                                    std::vector<MediumSpan>* spans) const {
    float t0 = tMin, t1 = tMax;
    if (box_) {
        // The ray in object space keeps its parameter t (the direction is not
        // renormalised).
        Ray local(objectFromWorld_.ApplyPoint(ray.o), objectFromWorld_.ApplyVector(ray.d),
                  tMax);
        float a, b;
        if (!box_->Intersect(local, &a, &b)) return;
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
    }
    if (t1 > t0) spans->push_back({t0, t1, c_.SigmaT().MaxComponent(), true});
}

std::string HomogeneousMedium::ToString() const {
    std::ostringstream os;
    os << "HomogeneousMedium{sigma_a=" << c_.sigma_a << " sigma_s=" << c_.sigma_s
       << " Le=" << c_.Le << " phase=" << phase_->ToString();
    if (box_) os << " box=" << *box_;
    os << "}";
    return os.str();
}

}  // namespace mlt
