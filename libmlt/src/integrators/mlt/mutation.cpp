#include "mlt/integrators/mlt/mutation.h"

#include <algorithm>
#include <cmath>

namespace mlt {

const char* ToString(MutationType t) {
    switch (t) {
        case MutationType::Bidirectional: return "bidirectional";
        case MutationType::Sensor: return "sensor";
        case MutationType::Light: return "light";
        default: return "propagation";
    }
}

double Acceptance(const MltPath& x, const Proposal& p) {
    if (!(p.y.luminance > 0) || !(p.transitionForward > 0)) return 0;
    if (!(x.luminance > 0)) return 1;
    // A product of two ratios: each of f and T may be far from 1 (f scales like
    // length^-2 per surface vertex), and their products could overflow.
    double r = (double(p.y.luminance) / double(x.luminance)) *
               (p.transitionReverse / p.transitionForward);
    if (std::isnan(r)) return 0;
    return std::min(1.0, r);
}

bool SamePath(const MltPath& x, const MltPath& y) {
    if (x.v.size() != y.v.size()) return false;
    for (size_t i = 0; i < x.v.size(); ++i)
        if (!SameVertex(x.v[i], y.v[i])) return false;
    return true;
}

}  // namespace mlt
