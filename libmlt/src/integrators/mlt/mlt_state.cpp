#include "mlt/integrators/mlt/mlt_state.h"

#include <map>
#include <type_traits>

#include "mlt/core/bytes.h"
#include "mlt/core/error.h"
#include "mlt/integrators/shard_file.h"

namespace mlt {
namespace {

static_assert(std::is_trivially_copyable_v<Vertex>);
static_assert(std::is_trivially_copyable_v<Rng>);
static_assert(std::is_trivially_copyable_v<ChainStats>);
static_assert(std::is_trivially_copyable_v<RenderStats>);

/// A vertex as saved: its pointers replaced by indices (-1 = none).
struct SavedVertex {
    Vertex v;
    int32_t bsdf = -1, light = -1;
};

}  // namespace

std::string SaveChainStates(const std::vector<ChainState>& chains, const Scene& scene) {
    std::map<const Bsdf*, int32_t> bsdfs;
    for (size_t i = 0; i < scene.ShapeBsdfs().size(); ++i)
        bsdfs.emplace(scene.ShapeBsdfs()[i].get(), int32_t(i));
    std::map<const Light*, int32_t> lights;
    for (size_t i = 0; i < scene.Lights().size(); ++i)
        lights.emplace(scene.Lights()[i].get(), int32_t(i));
    ByteWriter w("MLTCHAINS1\n");
    w.Put(uint64_t(chains.size()));
    for (const ChainState& c : chains) {
        w.Put(uint8_t(c.started));
        w.Put(uint8_t(c.dead));
        w.Put(c.done);
        w.Put(c.rng);
        std::vector<SavedVertex> v(c.path.v.size());
        for (size_t i = 0; i < v.size(); ++i) {
            v[i].v = c.path.v[i];
            v[i].v.bsdf = nullptr;
            v[i].v.light = nullptr;
            if (const Bsdf* b = c.path.v[i].bsdf) v[i].bsdf = bsdfs.at(b);
            if (const Light* l = c.path.v[i].light) v[i].light = lights.at(l);
        }
        w.PutArray(v);
        w.PutArray(c.path.T);
        w.Put(c.path.color);
        w.Put(c.path.luminance);
        w.Put(c.path.pRaster);
    }
    return w.Take();
}

std::vector<ChainState> LoadChainStates(const std::string& bytes, const Scene& scene,
                                        const std::string& file) {
    ByteReader r(bytes, file, "MLTCHAINS1\n", "chain states");
    const uint64_t n = r.Get<uint64_t>();
    if (n > (1u << 20)) throw InputError(file, "", "chain states of a bad count");
    std::vector<ChainState> chains(static_cast<size_t>(n));
    for (ChainState& c : chains) {
        c.started = r.Get<uint8_t>() != 0;
        c.dead = r.Get<uint8_t>() != 0;
        c.done = r.Get<uint64_t>();
        c.rng = r.Get<Rng>();
        const uint64_t vertices = r.Get<uint64_t>();
        if (vertices > 4096) throw InputError(file, "", "a chain path of a bad length");
        // Written by PutArray: the count (read above), then the vertices.
        for (uint64_t i = 0; i < vertices; ++i) {
            SavedVertex s = r.Get<SavedVertex>();
            if (s.bsdf >= int32_t(scene.ShapeBsdfs().size()) ||
                s.light >= int32_t(scene.Lights().size()))
                throw InputError(file, "", "a chain path not of this scene");
            s.v.bsdf = s.bsdf >= 0 ? scene.ShapeBsdfs()[size_t(s.bsdf)].get() : nullptr;
            s.v.light = s.light >= 0 ? scene.Lights()[size_t(s.light)].get() : nullptr;
            c.path.v.push_back(s.v);
        }
        c.path.T = r.GetArray<RGB>(vertices ? vertices - 1 : 0, true);
        c.path.color = r.Get<RGB>();
        c.path.luminance = r.Get<double>();
        c.path.pRaster = r.Get<Vec2>();
    }
    r.End();
    return chains;
}

std::string SaveBootstrap(const Bootstrap& bs) {
    ByteWriter w("MLTBOOT1\n");
    w.Put(bs.b);
    w.Put(bs.bVariance);
    w.Put(bs.samples);
    w.Put(bs.rays);
    w.Put(bs.bad);
    w.PutArray(bs.pool);
    w.PutArray(bs.cdf);
    return w.Take();
}

Bootstrap LoadBootstrap(const std::string& bytes, const std::string& file) {
    ByteReader r(bytes, file, "MLTBOOT1\n", "bootstrap");
    Bootstrap bs;
    bs.b = r.Get<double>();
    bs.bVariance = r.Get<double>();
    bs.samples = r.Get<uint64_t>();
    bs.rays = r.Get<uint64_t>();
    bs.bad = r.Get<uint64_t>();
    const uint64_t pool = r.Get<uint64_t>();
    if (pool > bs.samples) throw InputError(file, "", "a bootstrap pool of a bad size");
    bs.pool.resize(size_t(pool));
    for (uint32_t& p : bs.pool) p = r.Get<uint32_t>();
    bs.cdf = r.GetArray<double>(bs.pool.size());
    r.End();
    return bs;
}

std::string SaveEmission(const MediumEmission& e) {
    ByteWriter w("MLTEMIT1\n");
    w.PutBytes(PackImage(e.image));
    w.Put(int32_t(e.spp));
    w.Put(e.samples);
    w.Put(e.rays);
    w.Put(e.bad);
    w.Put(uint8_t(e.interrupted));
    w.Put(e.seconds);
    return w.Take();
}

MediumEmission LoadEmission(const std::string& bytes, const std::string& file) {
    ByteReader r(bytes, file, "MLTEMIT1\n", "emission image");
    MediumEmission e;
    e.image = UnpackImage(r.GetBytes(), file);
    e.spp = r.Get<int32_t>();
    e.samples = r.Get<uint64_t>();
    e.rays = r.Get<uint64_t>();
    e.bad = r.Get<uint64_t>();
    e.interrupted = r.Get<uint8_t>() != 0;
    e.seconds = r.Get<double>();
    r.End();
    return e;
}

std::string SaveDirect(const RenderResult& r) {
    ByteWriter w("MLTDIRECT1\n");
    w.Put(r.stats);
    w.PutBytes(PackImage(r.image));
    return w.Take();
}

RenderResult LoadDirect(const std::string& bytes, const std::string& file) {
    ByteReader r(bytes, file, "MLTDIRECT1\n", "direct image");
    RenderResult d;
    d.stats = r.Get<RenderStats>();
    d.image = UnpackImage(r.GetBytes(), file);
    r.End();
    return d;
}

std::string SaveChainStats(const ChainStats& s) {
    ByteWriter w("MLTCSTAT1\n");
    w.Put(s);
    return w.Take();
}

ChainStats LoadChainStats(const std::string& bytes, const std::string& file) {
    ByteReader r(bytes, file, "MLTCSTAT1\n", "chain statistics");
    const ChainStats s = r.Get<ChainStats>();
    r.End();
    return s;
}

}  // namespace mlt
