// Ray casting and path tracing throughput on scenes/cornell.json. Prints figures and
// ratios; asserts nothing. Targets (issue 2): the path tracer's ray casts per second,
// shading included, >= 60% of raw Embree rtcIntersect1 on the same scene; 2 threads
// >= 1.8x one thread.
//
// Raw Embree is called directly here (and only here outside libmlt/src/geometry) so
// that the renderer's own wrapper is measured against the library itself.
#include <embree3/rtcore.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/core/sampling.h"
#include "mlt/integrators/path_tracer.h"
#include "mlt/parallel/parallel.h"
#include "mlt/scene/scene_parser.h"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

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

RTCScene BuildRawEmbree(RTCDevice device, const mlt::Scene& scene) {
    RTCScene rs = rtcNewScene(device);
    for (const mlt::Shape& s : scene.Shapes()) {
        RTCGeometry g;
        if (s.IsSphere()) {
            g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
            float* v = (float*)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                       RTC_FORMAT_FLOAT4, 16, 1);
            const mlt::Sphere& sp = s.GetSphere();
            v[0] = sp.center.x; v[1] = sp.center.y; v[2] = sp.center.z; v[3] = sp.radius;
        } else {
            const mlt::TriangleMesh& m = s.Mesh();
            g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
            float* v = (float*)rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                       RTC_FORMAT_FLOAT3, 12,
                                                       m.positions.size() + 1);
            for (size_t i = 0; i < m.positions.size(); ++i) {
                v[3 * i] = m.positions[i].x; v[3 * i + 1] = m.positions[i].y;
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

double RawEmbreeRate(RTCScene rs, const std::vector<mlt::Ray>& rays) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    size_t hits = 0;
    auto t0 = Clock::now();
    for (const mlt::Ray& r : rays) {
        RTCRayHit rh;
        rh.ray.org_x = r.o.x; rh.ray.org_y = r.o.y; rh.ray.org_z = r.o.z;
        rh.ray.dir_x = r.d.x; rh.ray.dir_y = r.d.y; rh.ray.dir_z = r.d.z;
        rh.ray.tnear = 0; rh.ray.tfar = r.tMax; rh.ray.time = 0;
        rh.ray.mask = unsigned(-1); rh.ray.id = 0; rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rs, &ctx, &rh);
        hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    double s = Seconds(t0);
    if (hits == 0) std::printf("(no hits?)\n");
    return rays.size() / s;
}

double CasterRate(const mlt::Scene& scene, const std::vector<mlt::Ray>& rays) {
    size_t hits = 0;
    auto t0 = Clock::now();
    for (const mlt::Ray& r : rays) hits += bool(scene.Intersect(r));
    double s = Seconds(t0);
    if (hits == 0) std::printf("(no hits?)\n");
    return rays.size() / s;
}

struct PtRun {
    double raysPerSec, samplesPerSec;
};

PtRun RunPt(const mlt::Scene& scene, int threads) {
    mlt::ThreadPool pool(threads);
    mlt::PathTracer pt;
    mlt::RenderResult r = pt.Render(scene, pool, mlt::RenderControl{});
    return {r.stats.rays / r.stats.seconds, r.stats.samples / r.stats.seconds};
}

}  // namespace

int main(int argc, char** argv) {
    std::string path = argc > 1 ? argv[1] : MLT_SOURCE_DIR "/scenes/cornell.json";
    mlt::SceneDesc desc = mlt::ParseSceneFile(path);
    desc.film.width = desc.film.height = 160;
    desc.render.spp = 16;
    auto scene = mlt::Scene::Build(desc);
    mlt::EnableFlushToZero();

    std::vector<mlt::Ray> rays = RandomRays(scene->Bounds(), 2'000'000);
    RTCDevice device = rtcNewDevice(nullptr);
    RTCScene raw = BuildRawEmbree(device, *scene);
    double rawRate = RawEmbreeRate(raw, rays);
    double casterRate = CasterRate(*scene, rays);
    rtcReleaseScene(raw);
    rtcReleaseDevice(device);

    PtRun one = RunPt(*scene, 1), two = RunPt(*scene, 2);
    std::printf("scene: %s (160x160, 16 spp)\n", path.c_str());
    std::printf("%-44s %10.2f M rays/s\n", "raw Embree rtcIntersect1, random rays, 1 thread", rawRate * 1e-6);
    std::printf("%-44s %10.2f M rays/s  (%.0f%% of raw)\n", "RayCaster::Intersect + shading data",
                casterRate * 1e-6, 100 * casterRate / rawRate);
    std::printf("%-44s %10.2f M rays/s  (%.0f%% of raw; target >= 60%%)\n",
                "pt ray casts incl. shading, 1 thread", one.raysPerSec * 1e-6,
                100 * one.raysPerSec / rawRate);
    std::printf("%-44s %10.3f M samples/s\n", "pt samples, 1 thread", one.samplesPerSec * 1e-6);
    std::printf("%-44s %10.3f M samples/s\n", "pt samples, 2 threads", two.samplesPerSec * 1e-6);
    std::printf("%-44s %10.2fx  (target >= 1.8x)\n", "2 threads / 1 thread",
                two.samplesPerSec / one.samplesPerSec);
    return 0;
}
