// The `media` section: homogeneous fog and OpenVDB density grids, with phase functions.

#include <cmath>
#include <filesystem>

#include "json_scene.h"
#include "mlt/core/math.h"
#include "mlt/media/schlick_phase.h"

namespace mlt::json {
namespace {

const Range kNonNegative = Range::AtLeast(0);
const Range kAsymmetry = Range::Open(-1, 1);

/// An asymmetry parameter (g or k) within +-kMaxAsymmetry: the phase functions divide
/// by 1 - g^2 and 1 - k cos, and at g = 0.99999994 (the largest float below 1) mlt
/// rejected NaN/Inf contributions on some seeds (test/stat/extremes_test.cpp).
constexpr double kMaxAsymmetry = 0.9999;
float Asymmetry(const Value& v) {
    const double x = v.Number(kAsymmetry);
    if (!(std::abs(x) <= kMaxAsymmetry))
        v.Fail(
            "must be within [-0.9999, 0.9999]: closer to +-1 the phase function's peak "
            "leaves float precision");
    return float(x);
}

float SchlickK(Object& o, const Value& self) {
    std::optional<Value> k = o.Find("k"), g = o.Find("g");
    if (k && g) self.Fail("give either 'k' or 'g', not both");
    if (k) return Asymmetry(*k);
    if (g) {
        // Blasi et al.'s fit exceeds 1 for |g| > 0.938 (peak 1.0017): clamp into the
        // valid range, where the lobe is already as forward as the grid can show.
        float k = SchlickPhase::SchlickKFromG(Asymmetry(*g));
        return Clamp(k, -0.999f, 0.999f);
    }
    return 0;
}

PhaseDesc ParsePhase(const Value& value) {
    Object o(value);
    PhaseDesc p;
    p.loc = value.Loc();
    p.type = o.Require("type").Choice({"isotropic", "hg", "schlick", "schlick_mix"},
                                      "phase function type");
    if (p.type == "hg") {
        std::optional<Value> g = o.Find("g");
        p.g = g ? Asymmetry(*g) : 0.0f;
    }
    if (p.type == "schlick") p.k = SchlickK(o, value);
    if (p.type == "schlick_mix") {
        Value lobes = o.Require("lobes");
        double total = 0;
        for (const Value& l : lobes.Elements()) {
            Object lo(l);
            float k = SchlickK(lo, l);
            float w = float(lo.Require("weight").Number(Range::Above(0)));
            lo.RejectUnknownKeys();
            p.lobes.push_back({k, w});
            total += w;
        }
        if (p.lobes.empty()) lobes.Fail("needs at least one lobe");
        for (PhaseDesc::Lobe& l : p.lobes) l.weight = float(l.weight / total);
    }
    o.RejectUnknownKeys();
    return p;
}

std::optional<std::pair<Vec3, Vec3>> ParseBounds(Object& o) {
    std::optional<Value> b = o.Find("bounds");
    if (!b) return std::nullopt;
    Object bo(*b);
    Value lo = bo.Require("min"), hi = bo.Require("max");
    Vec3 a = lo.Vector3(), c = hi.Vector3();
    bo.RejectUnknownKeys();
    if (!(a.x < c.x && a.y < c.y && a.z < c.z))
        hi.Fail("must be above 'min' on every axis");
    return std::make_pair(a, c);
}

HomogeneousMediumDesc ParseHomogeneous(Object& o) {
    HomogeneousMediumDesc h;
    h.sigma_a = o.Colour("sigma_a", RGB(0), kNonNegative);
    h.sigma_s = o.Colour("sigma_s", RGB(0), kNonNegative);
    h.emission = o.Colour("emission", RGB(0), EmissionRange());
    return h;
}

/// The grids of the roles: `grids` {density, temperature, flame, color}, and the older
/// keys `grid` (density) and `emission_grid` (flame); one form per role.
void ParseGrids(Object& o, VdbMediumDesc* vdb) {
    struct Legacy {
        const char* key;
        VdbGridDesc* role;
    };
    const Legacy legacy[] = {{"grid", &vdb->density}, {"emission_grid", &vdb->flame}};
    auto name = [&](const Value& g, VdbGridDesc* role) {
        role->name = g.String();
        if (role == &vdb->density && role->name->empty())
            g.Fail(
                "must name the density grid (\"\" means none, and the density is "
                "needed)");
    };
    for (const Legacy& l : legacy)
        if (std::optional<Value> g = o.Find(l.key)) {
            name(*g, l.role);
            l.role->key = std::string("/") + l.key;
        }
    std::optional<Value> grids = o.Find("grids");
    if (!grids) return;
    Object go(*grids);
    const std::pair<const char*, VdbGridDesc*> roles[] = {
        {"density", &vdb->density},
        {"temperature", &vdb->temperature},
        {"flame", &vdb->flame},
        {"color", &vdb->color}};
    for (const auto& [key, role] : roles) {
        std::optional<Value> g = go.Find(key);
        if (!g) continue;
        for (const Legacy& l : legacy)
            if (role == l.role && role->name)
                g->Fail(std::string("give either '") + l.key + "' or 'grids/" + key +
                        "', not both: they name the same role");
        name(*g, role);
        role->key = std::string("/grids/") + key;
    }
    go.RejectUnknownKeys();
}

VdbMediumDesc ParseVdb(Object& o, const Value& self, const std::string& directory) {
    VdbMediumDesc vdb;
    Value file = o.Require("file");
    vdb.fileLoc = file.Loc();
    std::filesystem::path path(file.String());
    vdb.file = path.is_absolute() || directory.empty() ? path.string()
                                                       : (directory / path).string();
    ParseGrids(o, &vdb);
    vdb.densityScale = float(o.Number("density_scale", 1, kNonNegative));
    std::optional<Value> albedo = o.Find("albedo"), sa = o.Find("sigma_a"),
                         ss = o.Find("sigma_s");
    if (albedo && (sa || ss))
        self.Fail("give either 'albedo' or 'sigma_a'/'sigma_s', not both");
    if (sa || ss) {
        vdb.sigma_a = sa ? sa->Colour(kNonNegative) : RGB(0);
        vdb.sigma_s = ss ? ss->Colour(kNonNegative) : RGB(0);
    } else {
        RGB a = albedo ? albedo->Colour(Range::Closed(0, 1)) : RGB(1);
        vdb.sigma_s = a;
        vdb.sigma_a = RGB(1) - a;
    }
    vdb.emissionScale = float(o.Number("emission_scale", 1, EmissionRange()));
    vdb.emission = o.Colour("emission", RGB(1), EmissionRange());
    vdb.temperatureScale = float(o.Number("temperature_scale", 1, kNonNegative));
    vdb.temperatureOffset = float(o.Number("temperature_offset", 0, Range::Coordinate()));
    vdb.blackbodyIntensity = float(o.Number("blackbody_intensity", 1, EmissionRange()));
    vdb.levelSetToFog = o.Bool("level_set_to_fog", false);
    return vdb;
}

}  // namespace

std::vector<MediumDesc> ParseMedia(const Value& value, const std::string& directory) {
    std::vector<MediumDesc> media;
    for (const Value& element : value.Elements()) {
        Object o(element);
        MediumDesc m;
        m.loc = element.Loc();
        std::string type =
            o.Require("type").Choice({"homogeneous", "vdb"}, "medium type");
        if (type == "homogeneous")
            m.kind = ParseHomogeneous(o);
        else
            m.kind = ParseVdb(o, element, directory);
        m.bounds = ParseBounds(o);
        if (std::optional<Value> p = o.Find("phase"))
            m.phase = ParsePhase(*p);
        else
            m.phase.loc = {element.File(), element.ChildPath("phase")};
        if (std::optional<Value> t = o.Find("transform"))
            m.transform = ParseTransform(*t);
        o.RejectUnknownKeys();
        media.push_back(m);
    }
    return media;
}

}  // namespace mlt::json
