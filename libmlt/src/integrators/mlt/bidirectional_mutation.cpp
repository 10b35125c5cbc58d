#include "mlt/integrators/mlt/bidirectional_mutation.h"

#include <algorithm>
#include <cmath>

#include "mlt/integrators/mlt/walk.h"

namespace mlt {
namespace {

constexpr int kMaxLengthChange = 6;  // |ka - kd| at most

double DeletionWeight(int kd) {
    if (kd == 1) return 0.25;
    if (kd == 2) return 0.5;
    return std::ldexp(1.0, -kd);
}

double AdditionWeight(int ka, int kd) {
    int j = std::abs(ka - kd);
    return j == 0 ? 0.5 : 0.15 * std::ldexp(1.0, -(j - 1));
}

bool ValidAddition(int ka, int kd, int n, int maxVertices) {
    int nNew = n - kd + ka;
    return ka >= 1 && !(ka == 1 && kd == 1) && std::abs(ka - kd) <= kMaxLengthChange &&
           nNew >= 3 && nNew <= maxVertices;
}

/// Picks an index in proportion to `weights`; -1 when all are zero.
int Pick(const double* weights, int count, float u) {
    double total = 0;
    for (int i = 0; i < count; ++i) total += weights[i];
    if (!(total > 0)) return -1;
    double target = double(u) * total, acc = 0;
    int last = -1;
    for (int i = 0; i < count; ++i) {
        if (weights[i] <= 0) continue;
        acc += weights[i];
        last = i;
        if (target < acc) return i;
    }
    return last;
}

/// The discrete choices of one proposal.
struct Plan {
    int l, m, ka, ls;
    int S() const { return l + 1 + ls; }    ///< light-side vertices of the new path
    int Tn() const { return ka - 1 - ls; }  ///< new vertices grown from the eye side
};

std::optional<Plan> ChoosePlan(const Sampler& s, int n) {
    const int k = n - 1, maxV = s.ctx.settings.maxVertices;
    double del[64] = {}, add[64] = {};
    const int kdMax = std::min(k + 1, 63);
    for (int kd = 1; kd <= kdMax; ++kd) del[kd] = DeletionWeight(kd);
    int kd = Pick(del, kdMax + 1, s.rng.Uniform());
    int places = BidirectionalMutation::DeletionPlaces(kd, k);
    int place = int(s.rng.UniformInt(uint32_t(places)));
    Plan p;
    p.l = kd == 1 ? place : place - 1;
    p.m = p.l + kd;
    const int kaMax = std::min(kd + kMaxLengthChange, 63);
    for (int ka = 1; ka <= kaMax; ++ka)
        add[ka] = ValidAddition(ka, kd, n, maxV) ? AdditionWeight(ka, kd) : 0;
    p.ka = Pick(add, kaMax + 1, s.rng.Uniform());
    uint32_t split = s.rng.UniformInt(uint32_t(std::max(1, p.ka)));
    if (p.ka < 1) return std::nullopt;
    p.ls = p.l == 0 ? 0 : int(split);
    return p;
}

/// Whether a split may grow from the kept ends x_l (ls vertices) and x_m (tn): not from a
/// singular vertex (other than the eye), whose scattered ray would land, with positive
/// probability, on the very vertex it replaces (a second way to make the same path that
/// the maximal common prefix and suffix would not see). A section must be bounded by
/// non-singular vertices (or regrown whole from the light or the eye).
bool Regrowable(const MltPath& x, int l, int m, int ls, int tn) {
    if (ls >= 1 && l >= 1 && x.v[size_t(l)].delta) return false;
    if (tn >= 1 && m < x.Vertices() - 1 && x.v[size_t(m)].delta) return false;
    return true;
}

/// y = x_0 .. x_l and the ls new light-side vertices.
bool GrowLightSide(const Sampler& s, const MltPath& x, const Plan& p, MltPath* y) {
    y->v.assign(x.v.begin(), x.v.begin() + (p.l + 1));
    y->T.assign(x.T.begin(), x.T.begin() + std::max(0, p.l));
    if (p.ls == 0) return true;
    std::vector<Vertex> grown;
    std::vector<RGB> grownT;
    if (p.l == -1) {
        std::optional<LightStart> start = SampleLightStart(Walker(s));
        if (!start) return false;
        start->v.beta = RGB(1);
        y->v.push_back(start->v);
        if (!WalkAlong(s, y->v[0], start->ray.d, p.ls - 1, TransportMode::Importance,
                       &grown, &grownT))
            return false;
    } else if (!ExtendWalk(s, &y->v.back(), &y->v[size_t(p.l - 1)], p.ls,
                           TransportMode::Importance, &grown, &grownT)) {
        return false;
    }
    y->v.insert(y->v.end(), grown.begin(), grown.end());
    y->T.insert(y->T.end(), grownT.begin(), grownT.end());
    return true;
}

/// The eye side: x_m .. x_k (in `kept`) and the new vertices grown from x_m, in walk
/// order, with the edge into each.
bool GrowEyeSide(const Sampler& s, const MltPath& x, const Plan& p,
                 std::vector<Vertex>* kept, std::vector<Vertex>* grown,
                 std::vector<RGB>* grownT) {
    kept->assign(x.v.begin() + p.m, x.v.end());
    if (p.Tn() == 0) return true;
    const Vertex* next = kept->size() >= 2 ? &(*kept)[1] : nullptr;
    // With s = 0 the eye side ends on the light vertex, which may be at infinity.
    return ExtendWalk(s, &(*kept)[0], next, p.Tn(), TransportMode::Radiance, grown,
                      grownT, p.S() == 0);
}

/// Joins the light side in y to the eye side with a shadow ray (or, for s = 0, makes
/// the eye side's last vertex the light vertex) and appends the eye side.
bool Join(const Sampler& s, const MltPath& x, const Plan& p,
          const std::vector<Vertex>& kept, const std::vector<Vertex>& grown,
          const std::vector<RGB>& grownT, MltPath* y) {
    const Vertex& eyeEnd = grown.empty() ? kept[0] : grown.back();
    if (y->v.empty()) {
        if (!eyeEnd.light || eyeEnd.IsDeltaLight()) return false;
    } else {
        const Vertex& lightEnd = y->v.back();
        if (lightEnd.delta || eyeEnd.delta || eyeEnd.infinite) return false;
        if (!lightEnd.infinite && lightEnd.p == eyeEnd.p) return false;  // no edge
        RGB Tc = VisibleEdgeT(s, lightEnd, eyeEnd);
        if (Tc.IsBlack()) return false;
        y->T.push_back(Tc);
    }
    for (size_t i = grown.size(); i-- > 0;) {
        y->v.push_back(grown[i]);
        y->T.push_back(grownT[i]);
    }
    y->v.insert(y->v.end(), kept.begin(), kept.end());
    y->T.insert(y->T.end(), x.T.begin() + p.m, x.T.end());
    y->v[0].delta = false;
    return true;
}

}  // namespace

double BidirectionalMutation::DeletionProbability(int kd, int n) {
    const int k = n - 1;
    if (kd < 1 || kd > k + 1) return 0;
    double total = 0;
    for (int j = 1; j <= k + 1; ++j) total += DeletionWeight(j);
    return DeletionWeight(kd) / total;
}

double BidirectionalMutation::AdditionProbability(int ka, int kd, int n,
                                                  int maxVertices) {
    if (!ValidAddition(ka, kd, n, maxVertices)) return 0;
    double total = 0;
    for (int j = 1; j <= kd + kMaxLengthChange; ++j)
        if (ValidAddition(j, kd, n, maxVertices)) total += AdditionWeight(j, kd);
    return AdditionWeight(ka, kd) / total;
}

int BidirectionalMutation::DeletionPlaces(int kd, int k) {
    if (kd < 1 || kd > k + 1) return 0;
    return kd == 1 ? k : k - kd + 2;
}

std::optional<MltPath> BidirectionalMutation::Propose(const Sampler& s,
                                                      const MltPath& x) const {
    std::optional<Plan> plan = ChoosePlan(s, x.Vertices());
    if (!plan || !Regrowable(x, plan->l, plan->m, plan->ls, plan->Tn()))
        return std::nullopt;
    MltPath y;
    std::vector<Vertex> kept, grown;
    std::vector<RGB> grownT;
    if (!GrowLightSide(s, x, *plan, &y)) return std::nullopt;
    if (!GrowEyeSide(s, x, *plan, &kept, &grown, &grownT)) return std::nullopt;
    if (!Join(s, x, *plan, kept, grown, grownT, &y)) return std::nullopt;
    return y;
}

namespace {

/// The density of the vertices y_l+1 .. y_m'-1 that a deletion (l, m) of x and an
/// addition of ka = m' - l edges regrow, summed over the light/eye splits.
double RegrowthDensity(const Scene& scene, const MltPath& y, const PathDensities& dy,
                       int l, int ka) {
    double sum = 0;
    const int splits = l == 0 ? 1 : ka;
    for (int ls = 0; ls < splits; ++ls) {
        const int s = l + 1 + ls;
        // y's kept ends are x's: y_l and y_(l + ka) (= x_m).
        if (!Regrowable(y, l, l + ka, ls, ka - 1 - ls)) continue;
        double p = 1;
        if (s == 0) {
            if (!y.v[0].light || y.v[0].IsDeltaLight()) continue;
            // An escaped eye side reaches one of the infinite lights, chosen uniformly.
            if (y.v[0].infinite) p /= double(scene.InfiniteLights().size());
        } else if (!StrategyPossible(dy, s)) {
            continue;
        }
        for (int i = l + 1; i < s; ++i) p *= dy.pL[size_t(i)];
        for (int i = s; i < l + ka; ++i) p *= dy.pE[size_t(i)];
        sum += p;
    }
    return sum / splits;
}

/// One way of producing y from x: delete x_l+1 .. x_m-1, regrow up to y's x_m at m'.
double WayDensity(const Scene& scene, const MltPath& x, const MltPath& y,
                  const PathDensities& dy, int l, int m, int mNew, int maxVertices) {
    const int n = x.Vertices(), kd = m - l, ka = mNew - l;
    const int places = BidirectionalMutation::DeletionPlaces(kd, n - 1);
    if (kd < 1 || ka < 1 || places == 0 || (kd == 1 && l < 0)) return 0;
    double choice = BidirectionalMutation::DeletionProbability(kd, n) / places *
                    BidirectionalMutation::AdditionProbability(ka, kd, n, maxVertices);
    if (!(choice > 0)) return 0;
    return choice * RegrowthDensity(scene, y, dy, l, ka);
}

}  // namespace

double BidirectionalMutation::Transition(const MltContext& ctx, const MltPath& x,
                                         const MltPath& y) const {
    const int n = x.Vertices(), ny = y.Vertices();
    if (n < 2 || ny < 2 || SamePath(x, y)) return 0;
    // The maximal common prefix and suffix (the eye is always kept).
    int prefix = 0;
    while (prefix < std::min(n, ny) - 1 &&
           SameVertex(x.v[size_t(prefix)], y.v[size_t(prefix)]))
        ++prefix;
    int suffix = 0;
    while (prefix + suffix < std::min(n, ny) &&
           SameVertex(x.v[size_t(n - 1 - suffix)], y.v[size_t(ny - 1 - suffix)]))
        ++suffix;
    if (suffix == 0) return 0;
    const int l = prefix - 1, m = n - suffix, mNew = ny - suffix;
    const int maxV = ctx.settings.maxVertices;
    PathDensities dy = FullPathDensities(ctx.scene, y);
    double T = WayDensity(ctx.scene, x, y, dy, l, m, mNew, maxV);
    // A regenerated delta-position light lands where it was: deleting it is another way.
    if (prefix == 1 && x.v[0].IsDeltaLight())
        T += WayDensity(ctx.scene, x, y, dy, -1, m, mNew, maxV);
    return T;
}

}  // namespace mlt
