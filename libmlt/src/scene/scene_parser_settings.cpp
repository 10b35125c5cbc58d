// The `camera`, `film` and `render` sections.

#include <cmath>

#include "json_scene.h"

namespace mlt::json {
namespace {

/// Fails unless eye, look_at and up give a well-defined view frame.
void CheckViewFrame(const CameraDesc& camera, Object& o) {
    Vec3 view = camera.lookAt - camera.eye;
    float viewLength = Length(view);
    // Relative to the positions: a scene 1e-7 units across is as valid as one 1e7.
    float scale = std::max(Length(camera.eye), Length(camera.lookAt));
    if (!(viewLength > 1e-6f * scale) || !(viewLength > 0)) {
        o.Find("look_at").value_or(o.Self()).Fail(
            "look_at equals eye, so the view direction is undefined");
    }
    float upLength = Length(camera.up);
    Value upAt = o.Find("up").value_or(o.Self());
    if (!(upLength > 0)) upAt.Fail("up must be a non-zero vector");
    float sinAngle = Length(Cross(view / viewLength, camera.up / upLength));
    if (!(sinAngle > 1e-4f))
        upAt.Fail("up is parallel to the view direction (look_at - eye)");
}

MutationWeights ParseMutationWeights(const Value& value) {
    Object o(value);
    MutationWeights w = DefaultMutationWeights();
    for (const MutationKind& k : kMutationKinds)
        w[size_t(k.type)] = o.Number(k.name, w[size_t(k.type)], Range::AtLeast(0));
    o.RejectUnknownKeys();
    // The perturbations keep a path's length and its light end: without the
    // bidirectional mutation a chain cannot reach every path (not ergodic, biased).
    if (!(w[size_t(MutationType::Bidirectional)] > 0))
        o.Find(ToString(MutationType::Bidirectional))
            ->Fail(
                "must be > 0: the perturbations alone keep a path's length and light "
                "end, so "
                "the chains would not reach every path");
    return w;
}

MarcherDesc ParseMarcher(const Value& value) {
    Object o(value);
    MarcherDesc m;
    m.loc = value.Loc();
    m.method = o.Choice("method", m.method,
                        {"equidistant", "stratified", "random_offset", "delta"},
                        "marcher method");
    m.step = float(o.Number("step", m.step, Range::Above(0)));
    m.stepGrowth = float(o.Number("step_growth", m.stepGrowth, Range::AtLeast(0)));
    o.RejectUnknownKeys();
    return m;
}

}  // namespace

CameraDesc ParseCamera(const Value& value) {
    Object o(value);
    CameraDesc c;
    c.loc = value.Loc();
    o.Choice("type", "pinhole", {"pinhole"}, "camera type");
    c.eye = o.Vector3("eye", c.eye);
    c.lookAt = o.Vector3("look_at", c.lookAt);
    c.up = o.Vector3("up", c.up);
    c.fovDegrees = float(o.Number("fov", c.fovDegrees, Range::Open(0, 180)));
    o.RejectUnknownKeys();
    CheckViewFrame(c, o);
    return c;
}

FilmDesc ParseFilm(const Value& value) {
    constexpr int kMaxResolution = 32768;
    Object o(value);
    FilmDesc f;
    f.loc = value.Loc();
    f.width = o.Int("width", f.width, Range::Closed(1, kMaxResolution));
    f.height = o.Int("height", f.height, Range::Closed(1, kMaxResolution));
    f.exposure = float(o.Number("exposure", f.exposure, Range::Closed(-64, 64)));
    o.RejectUnknownKeys();
    return f;
}

void CheckRenderAgainstFilm(const RenderDesc& r, const FilmDesc& f, Object& render) {
    // A perturbation wider than the image moves a path anywhere on it (the bidirectional
    // mutation's job) and a huge one sends non-finite rays; the bound is the image's
    // width + height in pixels.
    const double extent = double(f.width) + double(f.height);
    for (const char* key : {"dmin", "dmax"})
        if (std::optional<Value> v = render.Find(key))
            if (v->Number(Range::AtLeast(0)) > extent)
                v->Fail("must be at most the film's width + height (" +
                        std::to_string(int(extent)) + " pixels)");
    // Mutation counts are exact in double and in the chains' 64-bit counters.
    if (r.mutationsPerPixel * double(f.width) * double(f.height) > 9007199254740992.0)
        render.Find("mutations_per_pixel")
            .value_or(render.Self())
            .Fail("times the film's pixels must be at most 2^53 mutations");
}

RenderDesc ParseRender(const Value& value) {
    Object o(value);
    RenderDesc r;
    r.loc = value.Loc();
    r.marcher.loc = {value.File(), value.ChildPath("marcher")};
    r.integrator =
        o.Choice("integrator", r.integrator, {"pt", "bdpt", "mlt", "auto"}, "integrator");
    r.sampler = o.Choice("sampler", r.sampler, {"independent", "sobol"}, "sampler");
    if (std::optional<Value> seed = o.Find("seed")) r.seed = seed->UInt64();
    r.spp = o.Int("spp", r.spp, Range::AtLeast(1));
    r.mutationsPerPixel =
        o.Number("mutations_per_pixel", r.mutationsPerPixel, Range::Open(0, 1e9));
    r.maxDepth = o.Int("max_depth", r.maxDepth, Range::AtLeast(0));
    r.timeLimit = o.Number("time_limit", r.timeLimit, Range::AtLeast(0));
    r.targetError = o.Number("target_error", r.targetError, Range::Closed(0, 1e9));
    r.sppGiven = o.Find("spp").has_value();
    r.mutationsGiven = o.Find("mutations_per_pixel").has_value();
    r.threads = o.Int("threads", r.threads, Range::Closed(0, kMaxThreads));
    r.bootstrapSamples =
        o.Int("bootstrap_samples", r.bootstrapSamples, Range::AtLeast(1));
    r.chains = o.Int("chains", r.chains, Range::AtLeast(0));
    if (std::optional<Value> weights = o.Find("mutation_weights"))
        r.mutationWeights = ParseMutationWeights(*weights);
    r.dmin = float(o.Number("dmin", r.dmin, Range::Open(0, kMaxPerturbation)));
    r.dmax = float(o.Number("dmax", r.dmax, Range::Closed(0, kMaxPerturbation)));
    r.maxMemoryMB = o.Number("max_memory", r.maxMemoryMB, Range::Closed(0, 1e9));
    if (r.dmax > 0 && !(r.dmax > r.dmin))
        o.Find("dmax")->Fail("dmax must be larger than dmin (or 0 for the default)");
    if (std::optional<Value> marcher = o.Find("marcher"))
        r.marcher = ParseMarcher(*marcher);
    if (std::optional<Value> frames = o.Find("frames")) r.frames = ParseFrames(*frames);
    o.RejectUnknownKeys();
    return r;
}

}  // namespace mlt::json
