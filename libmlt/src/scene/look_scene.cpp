// MakeLookScene and ReadLookGrids: a scene for one .vdb file (mlt-render --look).

#include "mlt/scene/look_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "mlt/core/error.h"

namespace mlt {
namespace {

using Json = nlohmann::ordered_json;

/// The camera's vertical field of view, degrees, and its direction from the volume's
/// centre (a three-quarter view from slightly above).
constexpr double kLookFov = 35;
const Vec3 kViewFrom{0.62f, 0.34f, 1.0f};
/// Where the sunlight comes from (above, from the camera's left), its irradiance and
/// the sky's radiance (a pale blue).
const Vec3 kSunFrom{-0.6f, 1.0f, 0.45f};
constexpr double kSunIrradiance = 2.5;
const Vec3 kSky{0.2f, 0.25f, 0.34f};

/// `x` to 6 significant digits, so that the printed scene reads well.
double Round(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return std::strtod(buf, nullptr);
}

Json Vector(const Vec3& v) { return Json::array({Round(v.x), Round(v.y), Round(v.z)}); }

/// The world box a grid's values reach: its voxel centres' box grown by half a voxel.
AABB Reach(const VdbGridInfo& g) {
    AABB box = g.worldBounds;
    box.lo = box.lo - g.voxelSize * 0.5f;
    box.hi = box.hi + g.voxelSize * 0.5f;
    return box;
}

double MeanExtent(const AABB& box) {
    const Vec3 e = box.Extent();
    return (double(e.x) + e.y + e.z) / 3;
}

bool IsLevelSet(const VdbGridInfo& g) { return g.gridClass == VdbGridClass::LevelSet; }

/// The box of every grid the medium reads.
AABB SceneBox(const LookGrids& grids) {
    AABB box = Reach(grids.density);
    for (const auto* role : {&grids.temperature, &grids.flame})
        for (const auto& [info, stats] : *role) box.Expand(Reach(info));
    return box;
}

/// The camera's distance from the centre of `box` along `-forward` at which every
/// corner of the box lies within 92% of the half-angles of the view (aspect =
/// width / height).
double FramingDistance(const AABB& box, const Vec3& forward, double aspect) {
    const Vec3 right = Normalize(Cross(forward, Vec3(0, 1, 0)));
    const Vec3 up = Cross(right, forward);
    const double tanV = 0.92 * std::tan(0.5 * kLookFov * M_PI / 180);
    const double tanH = tanV * aspect;
    double distance = 0;
    for (int i = 0; i < 8; ++i) {
        const Vec3 corner((i & 1) ? box.hi.x : box.lo.x, (i & 2) ? box.hi.y : box.lo.y,
                          (i & 4) ? box.hi.z : box.lo.z);
        const Vec3 p = corner - box.Center();
        const double depth = Dot(p, forward);  // beyond the centre
        distance = std::max({distance, std::abs(Dot(p, up)) / tanV - depth,
                             std::abs(Dot(p, right)) / tanH - depth});
    }
    return distance;
}

/// camera and film: a three-quarter view of `box`, framed (FramingDistance).
void AddCamera(const AABB& box, const LookOptions& options, Json& scene) {
    const Vec3 centre = box.Center();
    const Vec3 forward = -Normalize(kViewFrom);
    const double aspect = double(options.width) / options.height;
    const double distance = FramingDistance(box, forward, aspect);
    const Vec3 eye = centre - forward * float(std::max(distance, 1e-3));
    scene["camera"] = {{"type", "pinhole"},
                       {"eye", Vector(eye)},
                       {"look_at", Vector(centre)},
                       {"up", Json::array({0, 1, 0})},
                       {"fov", kLookFov}};
    scene["film"] = {{"width", options.width}, {"height", options.height}};
}

/// A grey ground at the bottom of `box`, far wider than the volume.
void AddGround(const AABB& box, Json& scene) {
    scene["materials"] = {{"ground", {{"type", "lambert"}, {"albedo", 0.25}}}};
    const Vec3 c = box.Center();
    const double size = std::max(100 * 0.5 * double(Length(box.Extent())), 1e-3);
    scene["shapes"] = Json::array({{{"type", "quad"},
                                    {"center", Vector(Vec3(c.x, box.lo.y, c.z))},
                                    {"normal", Json::array({0, 1, 0})},
                                    {"size", Round(size)},
                                    {"material", "ground"}}});
}

void AddLights(bool fire, Json& scene) {
    const double dim = fire ? kLookFireDim : 1;
    scene["lights"] =
        Json::array({{{"type", "sun"},
                      {"direction", Vector(-Normalize(kSunFrom))},
                      {"irradiance", Round(kSunIrradiance * dim)},
                      {"angular_radius", 0.5}},
                     {{"type", "environment"}, {"radiance", Vector(kSky * float(dim))}}});
}

/// The factor that makes `glow` (luminance per unit of the factor) `share` of
/// kLookGlow, within the scene format's limit of 1e30; 0 when nothing glows.
double GlowScale(double share, double glow) {
    return glow > 0 ? Round(std::min(share * kLookGlow / glow, 1e30)) : 0;
}

/// temperature_scale, temperature_offset and blackbody_intensity (look_scene.h).
void AddTemperature(const VdbGridInfo& g, const VdbValueStats& s, double share,
                    Json& medium) {
    const double scale = s.max >= 300 ? 1 : 1000;
    const double offset = std::max(0.0, -scale * s.min);
    const double hottest = (scale * s.max + offset) / 1000;  // thousands of kelvin
    medium["grids"]["temperature"] = g.name;
    medium["temperature_scale"] = scale;
    if (offset > 0) medium["temperature_offset"] = Round(offset);
    const double glow = std::pow(hottest, 4) * MeanExtent(Reach(g));
    medium["blackbody_intensity"] = GlowScale(share, glow);
}

/// emission_scale and an orange emission for a flame grid.
void AddFlame(const VdbGridInfo& g, const VdbValueStats& s, double share, Json& medium) {
    const Vec3 colour(1.0f, 0.45f, 0.12f);
    medium["grids"]["flame"] = g.name;
    medium["emission"] = Vector(colour);
    const double luminance = 0.2126 * colour.x + 0.7152 * colour.y + 0.0722 * colour.z;
    const double glow = s.max * MeanExtent(Reach(g)) * luminance;
    medium["emission_scale"] = GlowScale(share, glow);
}

/// The fraction of its box that a grid's active voxels fill.
double FillFraction(const VdbGridInfo& g) {
    const Vec3 box = Reach(g).Extent();
    const double voxels = double(g.voxelSize.x) * g.voxelSize.y * g.voxelSize.z;
    const double volume = double(box.x) * box.y * box.z;
    return volume > 0 ? std::clamp(double(g.activeVoxelCount) * voxels / volume, 0.0, 1.0)
                      : 1;
}

/// kLookOpticalDepth / (v L f^(1/3)) (look_scene.h).
double DensityScale(const LookGrids& grids) {
    const bool levelSet = IsLevelSet(grids.density);
    const double value = levelSet ? 1 : grids.densityStats.mean;
    const double fill = levelSet ? 1 : FillFraction(grids.density);
    const double length = MeanExtent(Reach(grids.density)) * std::cbrt(fill);
    return value > 0 && length > 0 ? Round(kLookOpticalDepth / (value * length)) : 0;
}

Json Medium(const std::string& file, const LookGrids& grids) {
    Json m = {{"type", "vdb"}, {"file", file}};
    m["grids"]["density"] = grids.density.name;
    if (IsLevelSet(grids.density)) m["level_set_to_fog"] = true;
    m["density_scale"] = DensityScale(grids);
    m["albedo"] = 0.9;
    m["phase"] = {{"type", "hg"}, {"g", 0.3}};
    const size_t glowing = grids.temperature.size() + grids.flame.size();
    const double share = glowing ? 1.0 / double(glowing) : 0;
    for (const auto& [info, stats] : grids.temperature)
        AddTemperature(info, stats, share, m);
    for (const auto& [info, stats] : grids.flame) AddFlame(info, stats, share, m);
    for (const auto& [role, name] : grids.skipped) m["grids"][role] = "";
    return m;
}

std::string Summary(const std::string& file, const LookGrids& grids, const Json& s) {
    const Json& m = s["media"][0];
    const Json& cam = s["camera"];
    std::string text = "look: " + file + ": density '" + grids.density.name + "' (" +
                       ToString(grids.density.gridClass) + ") x " +
                       m["density_scale"].dump();
    if (m.contains("blackbody_intensity"))
        text += ", temperature '" + m["grids"]["temperature"].get<std::string>() +
                "' x " + m["temperature_scale"].dump() + " K, blackbody " +
                m["blackbody_intensity"].dump();
    if (m.contains("emission_scale"))
        text += ", flame '" + m["grids"]["flame"].get<std::string>() + "' x " +
                m["emission_scale"].dump();
    text += "; camera " + cam["eye"].dump() + " -> " + cam["look_at"].dump() + ", fov " +
            cam["fov"].dump() + "; sun " + s["lights"][0]["irradiance"].dump() +
            ", sky " + s["lights"][1]["radiance"].dump() +
            "; ground y = " + s["shapes"][0]["center"][1].dump();
    return text;
}

bool IsFloat(const VdbGridInfo& g) { return g.valueType == "float"; }

/// The density grid (look_scene.h); null when the file has no float grid.
const VdbGridInfo* ChooseDensity(const std::vector<VdbGridInfo>& infos) {
    for (const VdbGridInfo& g : infos)
        if (g.role == "density" && IsFloat(g)) return &g;
    for (VdbGridClass c :
         {VdbGridClass::FogVolume, VdbGridClass::Unknown, VdbGridClass::LevelSet})
        for (const VdbGridInfo& g : infos)
            if (g.role.empty() && IsFloat(g) && g.gridClass == c) return &g;
    return nullptr;
}

/// "'a' (float, fog volume), 'v' (vec3s, unknown)" for messages.
std::string ListOf(const std::vector<VdbGridInfo>& infos) {
    std::string text;
    for (const VdbGridInfo& g : infos)
        text += (text.empty() ? "'" : ", '") + g.name + "' (" + g.valueType + ", " +
                ToString(g.gridClass) + ")";
    return text;
}

}  // namespace

LookGrids ReadLookGrids(const std::string& path) {
    const std::vector<VdbGridInfo> infos = DescribeVdbFile(path);
    const VdbGridInfo* density = ChooseDensity(infos);
    if (!density)
        throw InputError(path, "",
                         "no float grid to render as a density; the file has the "
                         "grids " +
                             ListOf(infos));
    LookGrids grids;
    grids.density = *density;
    if (!IsLevelSet(*density)) {
        grids.densityStats = ReadVdbValueStats(path, density->name);
        if (!(grids.densityStats.max > 0))
            throw InputError(path, "",
                             "grid '" + density->name +
                                 "' has no positive value: there is nothing to render");
    }
    for (const VdbGridInfo& g : infos) {
        if (g.role != "temperature" && g.role != "flame") continue;
        if (!IsFloat(g)) {
            grids.skipped.emplace_back(g.role, g.name);
            continue;
        }
        auto& list = g.role == "temperature" ? grids.temperature : grids.flame;
        list.emplace_back(g, ReadVdbValueStats(path, g.name));
    }
    return grids;
}

LookScene MakeLookScene(const std::string& vdbPath, const LookGrids& grids,
                        const LookOptions& options) {
    std::error_code ec;
    std::filesystem::path abs = std::filesystem::absolute(vdbPath, ec);
    const std::string file = ec ? vdbPath : abs.lexically_normal().string();
    const AABB box = SceneBox(grids);
    Json scene;
    AddCamera(box, options, scene);
    scene["render"] = {{"integrator", "pt"}, {"seed", 1}, {"spp", 65536}};
    if (options.timeLimit > 0) scene["render"]["time_limit"] = options.timeLimit;
    AddGround(box, scene);
    AddLights(!grids.temperature.empty() || !grids.flame.empty(), scene);
    scene["media"] = Json::array({Medium(file, grids)});

    LookScene look;
    look.json = scene.dump(2) + "\n";
    look.summary = Summary(vdbPath, grids, scene);
    if (IsLevelSet(grids.density))
        look.notes.push_back("grid '" + grids.density.name + "' of " + vdbPath +
                             " is a level set: rendered as a fog volume, 1 inside "
                             "(level_set_to_fog)");
    for (const auto& [role, name] : grids.skipped)
        look.notes.push_back("grid '" + name + "' of " + vdbPath +
                             " is not a float grid: it is not used as the " + role);
    return look;
}

}  // namespace mlt
