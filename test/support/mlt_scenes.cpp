#include "support/mlt_scenes.h"

#include <cmath>

#include "mlt/core/transform.h"
#include "mlt/integrators/integrators.h"
#include "mlt/integrators/mlt/bootstrap.h"
#include "mlt/media/vdb_generate.h"
#include "mlt/scene/scene_parser.h"
#include "support/paths.h"

namespace mlt::test {

std::string Fill(std::string text, const std::string& key, const std::string& value) {
    const std::string k = "{" + key + "}";
    for (size_t at = text.find(k); at != std::string::npos;
         at = text.find(k, at + value.size()))
        text.replace(at, k.size(), value);
    return text;
}

namespace {

const char* kBox = R"({
  "camera": { "eye": [0.1, 1.0, 3.2], "look_at": [0, 0.9, 0], "up": [0, 1, 0], "fov": 50 },
  "film": { "width": {W}, "height": {H} },
  "render": { "max_depth": 6 {RENDER} },
  "materials": {
    "wall": { "type": "lambert", "albedo": 0.7 },
    "red": { "type": "lambert", "albedo": [0.7, 0.15, 0.1] },
    "floor": { "type": "ward", "diffuse": 0.4, "specular": 0.3, "roughness": 0.15 },
    "glass": { "type": "dielectric", "ior": 1.5 },
    "mirror": { "type": "mirror", "reflectance": 0.9 }
  },
  "shapes": [
    { "type": "quad", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [2, 2], "material": "floor" },
    { "type": "quad", "center": [0, 2, 0], "normal": [0, -1, 0], "size": [2, 2], "material": "wall" },
    { "type": "quad", "center": [0, 1, -1], "normal": [0, 0, 1], "size": [2, 2], "material": "wall" },
    { "type": "quad", "center": [-1, 1, 0], "normal": [1, 0, 0], "size": [2, 2], "material": "red" },
    { "type": "quad", "center": [1, 1, 0], "normal": [-1, 0, 0], "size": [2, 2], "material": "wall" },
    { "type": "quad", "center": [0.75, 0.8, -0.5], "normal": [-1, 0, 0.4], "size": [0.6, 0.8],
      "material": "{MIRROR}" },
    { "type": "sphere", "center": [-0.3, 0.4, 0.1], "radius": 0.35, "material": "{GLASS}" },
    { "type": "quad", "center": [0, 1.99, 0], "normal": [0, -1, 0], "size": [0.5, 0.5],
      "material": "wall", "emission": 12 }
  ],
  "lights": [ { "type": "point", "position": [0.6, 1.7, 1.6], "intensity": 0.6 } ],
  "media": [ {MEDIUM} ]
})";

std::string Specular(std::string scene, bool specular) {
    return Fill(Fill(scene, "MIRROR", specular ? "mirror" : "wall"), "GLASS",
                specular ? "glass" : "red");
}

}  // namespace

std::string FogBoxScene(bool specular) {
    return Fill(Specular(kBox, specular), "MEDIUM",
                R"({ "type": "homogeneous", "sigma_a": [0.02, 0.03, 0.04],
        "sigma_s": [0.35, 0.3, 0.25], "phase": { "type": "hg", "g": 0.3 },
        "bounds": { "min": [-1, 0, -1], "max": [1, 2, 1.2] } })");
}

std::string VdbBoxScene(const std::string& dir, bool specular) {
    const std::string file = dir + "/blob.vdb";
    // A 24^3 blob of radius 0.45 around (0.2, 1.1, -0.2), with noise.
    Transform toWorld = Transform::Translate(Vec3(-0.4f, 0.5f, -0.8f)) *
                        Transform::Scale(Vec3(1.2f / 24));
    WriteVdbFromFunction(file, "density", {25, 25, 25}, toWorld, [](int i, int j, int k) {
        float x = (i - 12) / 12.0f, y = (j - 12) / 12.0f, z = (k - 12) / 12.0f;
        float r2 = x * x + y * y + z * z;
        float noise = float((i * 7 + j * 13 + k * 5) % 5) / 10.0f;
        return r2 < 0.8f ? (1 - r2 / 0.8f) * (0.8f + noise) : 0.0f;
    });
    return Fill(Specular(kBox, specular), "MEDIUM",
                R"({ "type": "vdb", "file": ")" + file +
                    R"(", "density_scale": 5, "albedo": 0.9,
        "phase": { "type": "hg", "g": 0.5 } })");
}

std::string Sized(const std::string& scene, int width, int height,
                  const std::string& render) {
    return Fill(
        Fill(Fill(scene, "W", std::to_string(width)), "H", std::to_string(height)),
        "RENDER", render);
}

namespace {

MltFixture FixtureFor(const SceneDesc& desc) {
    MltFixture f;
    f.scene = Scene::Build(desc);
    f.media = std::make_unique<CellMedia>(f.scene->Media(), desc.render.marcher.step);
    MltSettings s;
    s.maxVertices = desc.render.maxDepth + 2;
    s.dmin = desc.render.dmin;
    s.dmax = desc.render.dmax > 0 ? desc.render.dmax
                                  : 0.05f * (desc.film.width + desc.film.height);
    f.ctx = std::make_unique<MltContext>(MltContext{*f.scene, *f.media, s});
    return f;
}

}  // namespace

MltFixture MakeMltFixture(const std::string& json, const std::string& directory) {
    return FixtureFor(ParseSceneString(json, "test.json", directory));
}

MltFixture MakeMltFixtureFromFile(const std::string& file, int width, int height,
                                  int maxDepth) {
    return FixtureFor(ParseSceneFile(SourcePath(file),
                                     {{"/film/width", std::to_string(width)},
                                      {"/film/height", std::to_string(height)},
                                      {"/render/max_depth", std::to_string(maxDepth)}}));
}

std::vector<MltPath> BootstrapPaths(const MltContext& ctx, int count, uint64_t seed) {
    std::vector<MltPath> paths;
    uint64_t rays = 0;
    for (uint64_t i = 0; int(paths.size()) < count && i < 100000; ++i) {
        for (const StrategyResult& r : BootstrapSample(ctx, seed, i, &rays)) {
            std::optional<MltPath> x = ReplayStrategy(ctx, seed, i, r, &rays);
            if (x && int(paths.size()) < count) paths.push_back(std::move(*x));
        }
    }
    return paths;
}

MltPath WithVertex(const MltContext& ctx, const MltPath& x, int i, const Vertex& v) {
    MltPath y = x;
    y.v[size_t(i)] = v;
    for (int e : {i - 1, i})
        if (e >= 0 && e + 1 < y.Vertices())
            y.T[size_t(e)] =
                ctx.media.Transmittance(y.v[size_t(e)].p, y.v[size_t(e + 1)].p);
    return y;
}

std::optional<Vertex> SurfaceHit(const MltContext& ctx, const Vec3& origin,
                                 const Vec3& d) {
    std::optional<SurfaceInteraction> si = ctx.scene.Intersect(Ray(origin, Normalize(d)));
    if (!si) return std::nullopt;
    Vertex v = SurfaceVertex(*si, RGB(1));
    v.delta = IsSingularSurface(v);
    return v;
}

RenderResult RenderDescription(const SceneDesc& desc, int threads) {
    std::unique_ptr<const Scene> scene = Scene::Build(desc);
    auto integrator =
        MakeIntegrator(desc.render.integrator, desc.file, "/render/integrator");
    ThreadPool pool(threads);
    return integrator->Render(*scene, pool, RenderControl{});
}

PixelMean MeanOfRuns(const std::vector<double>& values) {
    double sum = 0, sum2 = 0;
    for (double v : values) {
        sum += v;
        sum2 += v * v;
    }
    const double n = double(values.size());
    PixelMean m;
    m.mean = sum / n;
    m.stdErr =
        n > 1 ? std::sqrt(std::max(0.0, (sum2 / n - m.mean * m.mean) / (n - 1))) : 0;
    return m;
}

}  // namespace mlt::test
