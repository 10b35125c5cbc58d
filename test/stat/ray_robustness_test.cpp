// Self-intersection and leak robustness of RayCaster + SpawnRay/SpawnRayTo at scene
// sizes from 1e-3 to 1e4 and far from the origin. Closed rooms (an axis-aligned box, a
// rotated box, a sphere) with inward normals; random walks of cosine-distributed rays
// between their walls, and shadow rays between random pairs of wall points.
//
// No statistical assertion: a correct caster never leaks, self-hits or blocks, so any
// count above 0 is a bug (false-alarm rate 0). The counts are not bit-exact values,
// but which rays are drawn depends on the CPU (Embree), so the seeds go through
// test::Seed and MLT_TEST_SEED explores other rays.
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
#include "support/stat_rule.h"

namespace mlt {
namespace {

enum class RoomKind { kBox, kRotatedBox, kSphere };

const char* Name(RoomKind k) {
    return k == RoomKind::kBox ? "box"
                               : (k == RoomKind::kRotatedBox ? "rotated box" : "sphere");
}

struct Config {
    RoomKind kind;
    float size;                  ///< edge of the box, diameter of the sphere
    Vec3 offset;                 ///< centre of the room
    bool embreeSpheres = false;  ///< spheres through Embree, not the direct path
};

std::ostream& operator<<(std::ostream& os, const Config& c) {
    return os << Name(c.kind) << (c.embreeSpheres ? " (Embree)" : "")
              << " size=" << c.size << " centre=" << c.offset;
}

struct Plane {  // in double: the reference against which Embree is judged
    double p[3], n[3];
};

double Dot3(const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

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
            for (uint32_t i = 0; i < m.TriangleCount(); ++i)
                planes.push_back(PlaneOf(m, i));
        }
        RayCasterOptions options;
        if (c.embreeSpheres) options.maxDirectSpheres = 0;
        caster =
            std::make_unique<RayCaster>(std::vector<const Shape*>{shape.get()}, options);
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
    double tol =
        1e-4 * room.config.size + 4.0 * Delta(p) * (1 + 1 / std::max(cosExit, 1e-3));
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
    Counts c = RunWalks(room, 100000, test::Seed(17));
    RunShadowRays(room, 100000, test::Seed(23), &c);
    std::cout << "[robustness] " << GetParam() << ": rays=" << c.rays
              << " leaks=" << c.leaks << " selfHits=" << c.selfHits
              << " mismatches=" << c.mismatches << " shadowRays=" << c.shadowRays
              << " blocked=" << c.blocked << "\n";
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
    // Scenes with many spheres hand them to Embree: the same checks on that path.
    for (Config c : scales) v.push_back({RoomKind::kSphere, c.size, c.offset, true});
    return v;
}

INSTANTIATE_TEST_SUITE_P(Scales, RayRobustness, ::testing::ValuesIn(Configs()));

/// Surfaces through the origin, seen from points near it, where the coordinates are
/// much smaller than the surface: an offset relative to |p| is then far below Embree's
/// single-precision error, which is relative to the primitive. Kind 0: a tilted square
/// centred at the origin. Kind 1: a sphere resting on the origin (a ball on a floor).
struct OriginCounts {
    int rays = 0, selfHits = 0, misses = 0, shadowRays = 0, blocked = 0;
};

/// A point near the origin on `shape`, within a distance spread over 6 decades below
/// `size`, and its normal.
void PointNearOrigin(const Shape& shape, float size, Rng& rng, Vec3* p, Vec3* ng) {
    float radius = size * std::pow(10.0f, -6 * rng.Uniform());
    if (shape.IsSphere()) {  // projected in double, as RayCaster refines its hits
        Vec3 q = SampleUniformSphere(rng.Uniform2()) * radius;
        const Sphere& s = shape.GetSphere();
        double d[3], len = 0;
        for (int k = 0; k < 3; ++k) d[k] = double(q[k]) - s.center[k], len += d[k] * d[k];
        for (int k = 0; k < 3; ++k)
            (*p)[k] = float(s.center[k] + s.radius * d[k] / std::sqrt(len));
    } else {  // on the square's diagonal (through the origin) and an in-plane axis
        const TriangleMesh& m = shape.Mesh();
        Vec3 diagonal = Normalize(m.positions[2]), side = Normalize(m.positions[1]);
        Vec2 disk = SampleConcentricDisk(rng.Uniform2());
        *p = diagonal * (radius * disk.x) + side * (radius * disk.y);
    }
    *ng = shape.Normal(0, *p);
}

OriginCounts RunNearOrigin(const Shape& shape, float size) {
    RayCaster caster({&shape});
    Rng rng(test::Seed(99));
    OriginCounts c;
    for (int i = 0; i < 100000; ++i) {
        Vec3 p, ng;
        PointNearOrigin(shape, size, rng, &p, &ng);
        bool inward = rng.Uniform() < 0.5f;  // into the sphere, or below the square
        Vec3 d = Frame::FromZ(inward ? -ng : ng)
                     .ToWorld(SampleCosineHemisphere(rng.Uniform2()));
        ++c.rays;
        auto hit = caster.Intersect(SpawnRay(p, ng, d));
        if (shape.IsSphere() && inward) {  // must reach the far side, 2 r cos(theta) away
            float chord = 2 * shape.GetSphere().radius * Dot(d, -ng);
            if (!hit)
                ++c.misses;
            else if (Distance(hit->p, p) < 0.5f * chord)
                ++c.selfHits;
        } else if (hit) {
            ++c.selfHits;
        }
        if (inward) continue;
        // Shadow rays both ways between p and a point in a medium on the outer side.
        Vec3 q = p + d * (size * rng.Uniform());
        c.shadowRays += 2;
        c.blocked += caster.Occluded(SpawnRayTo(p, ng, q, Vec3(0)));
        c.blocked += caster.Occluded(SpawnRayTo(q, Vec3(0), p, ng));
    }
    return c;
}

TEST(RayRobustness, SurfacesThroughTheOrigin) {
    Vec3 n = Normalize(Vec3(0.3f, 1, -0.45f));
    Vec3 u = Normalize(Cross(n, Vec3(0.2f, 0.1f, 1)));
    for (int kind : {0, 1}) {
        for (float size : {1e-3f, 1.0f, 1e4f}) {
            Shape shape = kind == 0 ? Shape(MakeQuad(Vec3(0), n, u, size, size))
                                    : Shape(Sphere{n * (size / 2), size / 2, false});
            OriginCounts c = RunNearOrigin(shape, size);
            std::cout << "[robustness] " << (kind == 0 ? "tilted square" : "sphere")
                      << " through the origin, size=" << size << ": rays=" << c.rays
                      << " selfHits=" << c.selfHits << " misses=" << c.misses
                      << " shadowRays=" << c.shadowRays << " blocked=" << c.blocked
                      << "\n";
            EXPECT_EQ(c.selfHits, 0) << shape;
            EXPECT_EQ(c.misses, 0) << shape;
            EXPECT_EQ(c.blocked, 0) << shape;
        }
    }
}

}  // namespace
}  // namespace mlt
