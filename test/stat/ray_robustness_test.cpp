// Self-intersection and leak robustness of RayCaster + SpawnRay/SpawnRayTo at scene
// sizes from 1e-3 to 1e4 and far from the origin. Closed rooms (an axis-aligned box, a
// rotated box, a sphere) with inward normals; random walks of cosine-distributed rays
// between their walls, and shadow rays between random pairs of wall points.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "mlt/core/frame.h"
#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/core/transform.h"
#include "mlt/geometry/ray_caster.h"

namespace mlt {
namespace {

enum class RoomKind { kBox, kRotatedBox, kSphere };

const char* Name(RoomKind k) {
    return k == RoomKind::kBox ? "box" : (k == RoomKind::kRotatedBox ? "rotated box" : "sphere");
}

struct Config {
    RoomKind kind;
    float size;    ///< edge of the box, diameter of the sphere
    Vec3 offset;   ///< centre of the room
};

std::ostream& operator<<(std::ostream& os, const Config& c) {
    return os << Name(c.kind) << " size=" << c.size << " centre=" << c.offset;
}

struct Plane {  // in double: the reference against which Embree is judged
    double p[3], n[3];
};

double Dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// A closed room with inward normals and the exact geometry of its walls.
struct Room {
    Config config;
    std::unique_ptr<Shape> shape;
    std::unique_ptr<RayCaster> caster;
    std::vector<Plane> planes;  // boxes: one per triangle, inward

    explicit Room(const Config& c) : config(c) {
        if (c.kind == RoomKind::kSphere) {
            shape = std::make_unique<Shape>(Sphere{c.offset, c.size / 2, true});
        } else {
            TriangleMesh m = MakeBox(Vec3(-c.size / 2), Vec3(c.size / 2), true);
            Transform t = Transform::Translate(c.offset);
            if (c.kind == RoomKind::kRotatedBox)
                t = t * Transform::RotateAxis(0, 27) * Transform::RotateAxis(1, -41) *
                    Transform::RotateAxis(2, 13);
            for (Vec3& p : m.positions) p = t.ApplyPoint(p);
            shape = std::make_unique<Shape>(m);
            for (uint32_t i = 0; i < m.TriangleCount(); ++i) planes.push_back(PlaneOf(m, i));
        }
        caster = std::make_unique<RayCaster>(std::vector<const Shape*>{shape.get()});
    }

    static Plane PlaneOf(const TriangleMesh& m, uint32_t tri) {
        double v[3][3];
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j) v[k][j] = m.positions[m.indices[3 * tri + k]][j];
        double e1[3], e2[3];
        for (int j = 0; j < 3; ++j) e1[j] = v[1][j] - v[0][j], e2[j] = v[2][j] - v[0][j];
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        double len = std::sqrt(Dot3(n, n));
        return {{v[0][0], v[0][1], v[0][2]}, {n[0] / len, n[1] / len, n[2] / len}};
    }

    /// Exact distance from `p` (on a wall) along unit `d` to the wall where the ray
    /// leaves, and the cosine there.
    double ExitDistance(const Vec3& p, const Vec3& d, double* cosExit) const {
        double o[3] = {p.x, p.y, p.z}, dir[3] = {d.x, d.y, d.z};
        if (config.kind == RoomKind::kSphere) {
            double c[3] = {config.offset.x, config.offset.y, config.offset.z}, oc[3];
            for (int j = 0; j < 3; ++j) oc[j] = o[j] - c[j];
            double r = config.size / 2.0, b = Dot3(oc, dir);
            double t = -b + std::sqrt(std::max(0.0, b * b - (Dot3(oc, oc) - r * r)));
            double q[3];
            for (int j = 0; j < 3; ++j) q[j] = (oc[j] + t * dir[j]) / r;
            *cosExit = std::abs(Dot3(q, dir));
            return t;
        }
        double best = INFINITY;
        for (const Plane& pl : planes) {
            double den = Dot3(dir, pl.n);
            if (den >= 0) continue;  // moving away from (or along) this wall
            double diff[3] = {pl.p[0] - o[0], pl.p[1] - o[1], pl.p[2] - o[2]};
            double t = Dot3(diff, pl.n) / den;
            if (t < best) best = t, *cosExit = -den;
        }
        return best;
    }
};

struct Counts {
    int rays = 0, leaks = 0, selfHits = 0, mismatches = 0, shadowRays = 0, blocked = 0;
};

/// Offset that SpawnRay applies at `p` (documented in ray_caster.cpp), for tolerances.
float Delta(const Vec3& p) { return 0x1p-18f * MaxComponent(Abs(p)); }

/// Checks one ray leaving wall point `p` (normal `n`) and returns the next wall point.
bool CheckBounce(const Room& room, const Vec3& p, const Vec3& n, Rng& rng, Counts* c,
                 Vec3* pNext, Vec3* nNext) {
    Vec3 nIn = FaceForward(n, room.config.offset - p);
    Vec3 d = Frame::FromZ(nIn).ToWorld(SampleCosineHemisphere(rng.Uniform2()));
    ++c->rays;
    auto hit = room.caster->Intersect(SpawnRay(p, n, d));
    if (!hit) {
        ++c->leaks;
        return false;
    }
    double cosExit = 1;
    double expected = room.ExitDistance(p, d, &cosExit);
    double got = Distance(hit->p, p);
    bool sameWall = room.config.kind != RoomKind::kSphere && Dot(hit->ng, n) > 0.9999f;
    if (sameWall || got < 0.5 * expected) {
        ++c->selfHits;
        return false;
    }
    double tol = 1e-4 * room.config.size + 4.0 * Delta(p) * (1 + 1 / std::max(cosExit, 1e-3));
    if (std::abs(got - expected) > tol) ++c->mismatches;
    *pNext = hit->p;
    *nNext = hit->ng;
    return true;
}

Counts RunWalks(const Room& room, int rays, uint64_t seed) {
    Counts c;
    Rng rng(seed);
    while (c.rays < rays) {
        AreaSample s = room.shape->SampleArea(rng.Uniform2(), rng.Uniform());
        Vec3 p = s.p, n = s.n;
        for (int step = 0; step < 100 && c.rays < rays; ++step)
            if (!CheckBounce(room, p, n, rng, &c, &p, &n)) break;
    }
    return c;
}

void RunShadowRays(const Room& room, int rays, uint64_t seed, Counts* c) {
    Rng rng(seed);
    for (int i = 0; i < rays; ++i) {
        AreaSample a = room.shape->SampleArea(rng.Uniform2(), rng.Uniform());
        AreaSample b = room.shape->SampleArea(rng.Uniform2(), rng.Uniform());
        ++c->shadowRays;
        if (room.caster->Occluded(SpawnRayTo(a.p, a.n, b.p, b.n))) ++c->blocked;
    }
}

class RayRobustness : public ::testing::TestWithParam<Config> {};

TEST_P(RayRobustness, NoSelfHitsNoLeaksNoBlockedShadowRays) {
    Room room(GetParam());
    Counts c = RunWalks(room, 100000, 17);
    RunShadowRays(room, 100000, 23, &c);
    std::cout << "[robustness] " << GetParam() << ": rays=" << c.rays << " leaks=" << c.leaks
              << " selfHits=" << c.selfHits << " mismatches=" << c.mismatches
              << " shadowRays=" << c.shadowRays << " blocked=" << c.blocked << "\n";
    EXPECT_EQ(c.leaks, 0);
    EXPECT_EQ(c.selfHits, 0);
    EXPECT_EQ(c.mismatches, 0);
    EXPECT_EQ(c.blocked, 0);
}

std::vector<Config> Configs() {
    std::vector<Config> v;
    const Config scales[] = {{RoomKind::kBox, 1e-3f, Vec3(0)},
                             {RoomKind::kBox, 1, Vec3(0)},
                             {RoomKind::kBox, 1e4f, Vec3(0)},
                             {RoomKind::kBox, 1, Vec3(1e4f, -7e3f, 4e3f)},
                             {RoomKind::kBox, 1e-3f, Vec3(0.5f, 1, -0.25f)}};
    for (RoomKind k : {RoomKind::kBox, RoomKind::kRotatedBox, RoomKind::kSphere})
        for (Config c : scales) v.push_back({k, c.size, c.offset});
    return v;
}

INSTANTIATE_TEST_SUITE_P(Scales, RayRobustness, ::testing::ValuesIn(Configs()));

/// A tilted square through the origin, seen from points near its centre, where the
/// coordinates are much smaller than the square: the offset relative to |p| is then
/// tiny compared with Embree's plane error (relative to the vertices). Any hit is a
/// self-hit, since the square is alone.
TEST(RayRobustness, TiltedPlaneThroughTheOrigin) {
    Vec3 n = Normalize(Vec3(0.3f, 1, -0.45f));
    Vec3 u = Normalize(Cross(n, Vec3(0.2f, 0.1f, 1)));
    Vec3 v = Cross(n, u);
    for (float size : {1e-3f, 1.0f, 1e4f}) {
        Shape quad(MakeQuad(Vec3(0), n, u, size, size));
        RayCaster caster({&quad});
        Rng rng(99);
        int rays = 0, selfHits = 0;
        for (int i = 0; i < 100000; ++i) {
            float radius = size * std::pow(10.0f, -6 * rng.Uniform());  // down to 1e-6 size
            Vec2 disk = SampleConcentricDisk(rng.Uniform2());
            Vec3 p = u * (radius * disk.x) + v * (radius * disk.y);
            Vec3 side = rng.Uniform() < 0.5f ? n : -n;
            Vec3 d = Frame::FromZ(side).ToWorld(SampleCosineHemisphere(rng.Uniform2()));
            ++rays;
            if (caster.Intersect(SpawnRay(p, quad.Normal(0, p), d))) ++selfHits;
        }
        std::cout << "[robustness] tilted plane through origin size=" << size
                  << ": rays=" << rays << " selfHits=" << selfHits << "\n";
        EXPECT_EQ(selfHits, 0) << "size " << size;
    }
}

}  // namespace
}  // namespace mlt
