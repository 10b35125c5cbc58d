// Ray casting and path tracing throughput on scenes/cornell.json. Prints figures and
// ratios; asserts nothing. Targets (issue 2): the path tracer's ray casts per second,
// shading included, >= 60% of raw Embree rtcIntersect1 on the same scene; 2 threads
// >= 1.8x one thread.
//
// Usage: raycast_bench [scene.json] [--rays N] [--spp N] [--repeat K] [--no-scaling]
// Each rate is the best of K interleaved runs (default 3), so that a burst of load from
// other processes on a shared machine does not land on one side of a ratio only. The
// ratios are against raw Embree on the whole scene; "triangles only" shows what
// Embree's sphere structure costs (RayCaster intersects a few spheres itself). For
// instruction counts, run under valgrind --tool=callgrind with small --rays/--spp,
// --repeat 1 and --no-scaling, and read the inclusive cost of RawEmbree*, Caster* and
// RunPt.
//
// Raw Embree is called directly here (and only here outside libmlt/src/geometry) so
// that the renderer's own wrapper is measured against the library itself.
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/integrators/path_tracer.h"
#include "mlt/parallel/parallel.h"
#include "mlt/scene/scene_parser.h"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a) {
    return std::chrono::duration<double>(Clock::now() - a).count();
}

std::vector<mlt::Ray> RandomRays(const mlt::AABB& b, int n) {
    mlt::Rng rng(1);
    std::vector<mlt::Ray> rays;
    mlt::Vec3 lo = b.lo + b.Extent() * 0.05f, ext = b.Extent() * 0.9f;
    for (int i = 0; i < n; ++i) {
        mlt::Vec3 o = lo + ext * mlt::Vec3(rng.Uniform(), rng.Uniform(), rng.Uniform());
        rays.emplace_back(o, mlt::SampleUniformSphere(rng.Uniform2()));
    }
    return rays;
}

/// The scene's shapes in a plain Embree scene (default flags, no filters); without its
/// spheres if `spheres` is false.
RTCScene BuildRawEmbree(RTCDevice device, const mlt::Scene& scene, bool spheres) {
    RTCScene rs = rtcNewScene(device);
    for (const mlt::Shape& s : scene.Shapes()) {
        if (s.IsSphere() && !spheres) continue;
        RTCGeometry g;
        if (s.IsSphere()) {
            g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
            float* v = (float*)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                       RTC_FORMAT_FLOAT4, 16, 1);
            const mlt::Sphere& sp = s.GetSphere();
            v[0] = sp.center.x;
            v[1] = sp.center.y;
            v[2] = sp.center.z;
            v[3] = sp.radius;
        } else {
            const mlt::TriangleMesh& m = s.Mesh();
            g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
            float* v = (float*)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                       RTC_FORMAT_FLOAT3, 12,
                                                       m.positions.size() + 1);
            for (size_t i = 0; i < m.positions.size(); ++i) {
                v[3 * i] = m.positions[i].x;
                v[3 * i + 1] = m.positions[i].y;
                v[3 * i + 2] = m.positions[i].z;
            }
            unsigned* idx = (unsigned*)rtcSetNewGeometryBuffer(
                g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, m.TriangleCount());
            for (size_t i = 0; i < m.indices.size(); ++i) idx[i] = m.indices[i];
        }
        rtcCommitGeometry(g);
        rtcAttachGeometry(rs, g);
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(rs);
    return rs;
}

// Not inlined, so that callgrind reports each measured loop on its own.
[[gnu::noinline]] double RawEmbreeRate(RTCScene rs, const std::vector<mlt::Ray>& rays) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    size_t hits = 0;
    auto t0 = Clock::now();
    for (const mlt::Ray& r : rays) {
        RTCRayHit rh;
        rh.ray.org_x = r.o.x;
        rh.ray.org_y = r.o.y;
        rh.ray.org_z = r.o.z;
        rh.ray.dir_x = r.d.x;
        rh.ray.dir_y = r.d.y;
        rh.ray.dir_z = r.d.z;
        rh.ray.tnear = 0;
        rh.ray.tfar = r.tMax;
        rh.ray.time = 0;
        rh.ray.mask = unsigned(-1);
        rh.ray.id = 0;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rs, &ctx, &rh);
        hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    double s = Seconds(t0);
    if (hits == 0) std::printf("(no hits?)\n");
    return rays.size() / s;
}

[[gnu::noinline]] double RawEmbreeOccludedRate(RTCScene rs,
                                               const std::vector<mlt::Ray>& rays) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    size_t hits = 0;
    auto t0 = Clock::now();
    for (const mlt::Ray& r : rays) {
        RTCRay ray;
        ray.org_x = r.o.x;
        ray.org_y = r.o.y;
        ray.org_z = r.o.z;
        ray.dir_x = r.d.x;
        ray.dir_y = r.d.y;
        ray.dir_z = r.d.z;
        ray.tnear = 0;
        ray.tfar = r.tMax;
        ray.time = 0;
        ray.mask = unsigned(-1);
        ray.id = 0;
        ray.flags = 0;
        rtcOccluded1(rs, &ctx, &ray);
        hits += ray.tfar == -mlt::kInfinity;
    }
    double s = Seconds(t0);
    if (hits == 0) std::printf("(no hits?)\n");
    return rays.size() / s;
}

[[gnu::noinline]] double CasterOccludedRate(const mlt::Scene& scene,
                                            const std::vector<mlt::Ray>& rays) {
    size_t hits = 0;
    auto t0 = Clock::now();
    for (const mlt::Ray& r : rays) hits += scene.Occluded(r);
    double s = Seconds(t0);
    if (hits == 0) std::printf("(no hits?)\n");
    return rays.size() / s;
}

[[gnu::noinline]] double CasterRate(const mlt::Scene& scene,
                                    const std::vector<mlt::Ray>& rays) {
    size_t hits = 0;
    auto t0 = Clock::now();
    for (const mlt::Ray& r : rays) hits += bool(scene.Intersect(r));
    double s = Seconds(t0);
    if (hits == 0) std::printf("(no hits?)\n");
    return rays.size() / s;
}

struct PtRun {
    double raysPerSec, samplesPerSec;
    uint64_t rays;
};

[[gnu::noinline]] PtRun RunPt(const mlt::Scene& scene, int threads) {
    mlt::ThreadPool pool(threads);
    mlt::PathTracer pt;
    mlt::RenderResult r = pt.Render(scene, pool, mlt::RenderControl{});
    return {r.stats.rays / r.stats.seconds, r.stats.samples / r.stats.seconds,
            r.stats.rays};
}

struct Options {
    std::string path = MLT_SOURCE_DIR "/scenes/cornell.json";
    int rays = 2'000'000, spp = 16, repeat = 3;
    bool scaling = true;
};

Options ParseOptions(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        auto next = [&] { return i + 1 < argc ? std::atoi(argv[++i]) : 0; };
        if (!std::strcmp(argv[i], "--rays"))
            o.rays = std::max(1, next());
        else if (!std::strcmp(argv[i], "--spp"))
            o.spp = std::max(1, next());
        else if (!std::strcmp(argv[i], "--repeat"))
            o.repeat = std::max(1, next());
        else if (!std::strcmp(argv[i], "--no-scaling"))
            o.scaling = false;
        else
            o.path = argv[i];
    }
    return o;
}

/// Best (highest) rates over the repeats.
struct Rates {
    double raw = 0, rawTriangles = 0, caster = 0, rawOccluded = 0, casterOccluded = 0;
    PtRun pt1{0, 0, 0}, pt2{0, 0, 0};
};

}  // namespace

int main(int argc, char** argv) {
    Options opt = ParseOptions(argc, argv);
    mlt::SceneDesc desc = mlt::ParseSceneFile(opt.path);
    desc.film.width = desc.film.height = 160;
    desc.render.spp = opt.spp;
    auto scene = mlt::Scene::Build(desc);
    mlt::EnableFlushToZero();

    std::vector<mlt::Ray> rays = RandomRays(scene->Bounds(), opt.rays);
    RTCDevice device = rtcNewDevice(nullptr);
    RTCScene raw = BuildRawEmbree(device, *scene, true);
    RTCScene rawTriangles = BuildRawEmbree(device, *scene, false);
    Rates best;
    for (int k = 0; k < opt.repeat; ++k) {  // interleaved: raw and ours see the same load
        best.raw = std::max(best.raw, RawEmbreeRate(raw, rays));
        best.rawTriangles =
            std::max(best.rawTriangles, RawEmbreeRate(rawTriangles, rays));
        best.caster = std::max(best.caster, CasterRate(*scene, rays));
        best.rawOccluded = std::max(best.rawOccluded, RawEmbreeOccludedRate(raw, rays));
        best.casterOccluded =
            std::max(best.casterOccluded, CasterOccludedRate(*scene, rays));
        PtRun pt = RunPt(*scene, 1);
        if (pt.raysPerSec > best.pt1.raysPerSec) best.pt1 = pt;
        if (!opt.scaling) continue;
        pt = RunPt(*scene, 2);
        if (pt.raysPerSec > best.pt2.raysPerSec) best.pt2 = pt;
    }
    rtcReleaseScene(rawTriangles);
    rtcReleaseScene(raw);
    rtcReleaseDevice(device);

    std::printf("scene: %s (160x160, %d spp; best of %d)\n", opt.path.c_str(), opt.spp,
                opt.repeat);
    std::printf("%-44s %10.2f M rays/s\n",
                "raw Embree rtcIntersect1, random rays, 1 thread", best.raw * 1e-6);
    std::printf("%-44s %10.2f M rays/s  (reference: the spheres' share)\n",
                "raw Embree rtcIntersect1, triangles only", best.rawTriangles * 1e-6);
    std::printf("%-44s %10.2f M rays/s  (%.0f%% of raw)\n",
                "RayCaster::Intersect + shading data", best.caster * 1e-6,
                100 * best.caster / best.raw);
    std::printf("%-44s %10.2f M rays/s\n", "raw Embree rtcOccluded1, same rays",
                best.rawOccluded * 1e-6);
    std::printf("%-44s %10.2f M rays/s  (%.0f%% of raw rtcOccluded1)\n",
                "RayCaster::Occluded", best.casterOccluded * 1e-6,
                100 * best.casterOccluded / best.rawOccluded);
    std::printf("%-44s %10.2f M rays/s  (%.0f%% of raw; target >= 60%%)\n",
                "pt ray casts incl. shading, 1 thread", best.pt1.raysPerSec * 1e-6,
                100 * best.pt1.raysPerSec / best.raw);
    std::printf("%-44s %10.3f M samples/s  (%llu rays per render)\n",
                "pt samples, 1 thread", best.pt1.samplesPerSec * 1e-6,
                (unsigned long long)best.pt1.rays);
    if (!opt.scaling) return 0;
    std::printf("%-44s %10.3f M samples/s\n", "pt samples, 2 threads",
                best.pt2.samplesPerSec * 1e-6);
    std::printf("%-44s %10.2fx  (target >= 1.8x)\n", "2 threads / 1 thread",
                best.pt2.samplesPerSec / best.pt1.samplesPerSec);
    return 0;
}
