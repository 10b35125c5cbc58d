// VdbMedium: the grids of its roles (density, flame, temperature), their checks, their
// geometry in world space, and the Medium interface over vdb_sampler.h's look-ups and
// majorant_grid.h's spans.
// OpenVDB stays in this folder (docs/design.md, "Third-party libraries"); the file is
// read through vdb_io.h.

#include "mlt/media/vdb_medium.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetUtil.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "majorant_grid.h"
#include "mlt/core/blackbody.h"
#include "mlt/core/error.h"
#include "mlt/core/math.h"
#include "vdb_grid_read.h"
#include "vdb_io.h"
#include "vdb_sampler.h"

namespace mlt {
namespace {

using openvdb::CoordBBox;
using openvdb::FloatGrid;
using openvdb::FloatTree;
using openvdb::Vec3d;
using vdb::ErrorSite;
using vdb::GridSampler;
using vdb::Quoted;

//////////////////////////////////////// Affine maps in double

/// The top three rows of an affine 4x4 (column vectors: p' = M p).
struct Affine {
    double m[3][4];

    static Affine From(const Transform& t) {
        Affine a;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) a.m[r][c] = t.m(r, c);
        return a;
    }
    Vec3d Point(double x, double y, double z) const {
        return {m[0][0] * x + m[0][1] * y + m[0][2] * z + m[0][3],
                m[1][0] * x + m[1][1] * y + m[1][2] * z + m[1][3],
                m[2][0] * x + m[2][1] * y + m[2][2] * z + m[2][3]};
    }
    Vec3d Point(const Vec3& p) const { return Point(p.x, p.y, p.z); }
    Vec3d Vector(const Vec3& v) const {
        return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
                m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    }
    double Determinant() const {
        return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
               m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    }
};

/// The grid's index-to-world map as an mlt::Transform. OpenVDB multiplies row vectors
/// (p' = p M), so the column-vector matrix is the transpose. Precondition: linear.
Transform GridWorldFromIndex(const openvdb::math::Transform& xform) {
    const openvdb::Mat4d m = xform.baseMap()->getAffineMap()->getMat4();
    std::array<double, 16> rowMajor;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) rowMajor[r * 4 + c] = m(c, r);
    return Transform(rowMajor);
}

/// Clips [*t0, *t1] to the parametric overlap of o + t d with the box [lo, hi].
/// Returns false when nothing of positive length is left.
bool ClipToBox(const Vec3d& o, const Vec3d& d, const Vec3d& lo, const Vec3d& hi,
               double* t0, double* t1) {
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {
            if (o[a] < lo[a] || o[a] > hi[a]) return false;
            continue;
        }
        const double inv = 1.0 / d[a];
        double tn = (lo[a] - o[a]) * inv, tf = (hi[a] - o[a]) * inv;
        if (tn > tf) std::swap(tn, tf);
        *t0 = std::max(*t0, tn);
        *t1 = std::min(*t1, tf);
    }
    return *t1 > *t0;
}

Vec3d ToVec3d(const Vec3& v) { return {v.x, v.y, v.z}; }

//////////////////////////////////////// Scanning and validating a grid

/// What one pass over every value of a tree (voxels and tiles, active or not) finds.
struct GridScan {
    uint64_t nonFinite = 0,
             negative = 0;  ///< counts of voxels (a tile counts its voxels)
    float mostNegative = 0;
    CoordBBox support;  ///< index bbox of the voxels with a non-zero value
    float activeMin = std::numeric_limits<float>::infinity();
    float activeMax = -std::numeric_limits<float>::infinity();
};

GridScan ScanTree(const FloatTree& tree) {
    GridScan s;
    for (auto it = tree.cbeginValueAll(); it; ++it) {
        const float v = *it;
        if (!std::isfinite(v)) {
            s.nonFinite += it.getVoxelCount();
            continue;
        }
        if (v < 0) {
            s.negative += it.getVoxelCount();
            s.mostNegative = std::min(s.mostNegative, v);
            continue;
        }
        if (it.isValueOn()) {
            s.activeMin = std::min(s.activeMin, v);
            s.activeMax = std::max(s.activeMax, v);
        }
        if (v != 0) s.support.expand(it.getBoundingBox());
    }
    return s;
}

/// `quantity` names what the values are ("a density", "an emission") in messages. The
/// background comes first: a NaN background would be counted as billions of NaN voxels
/// (every inactive tile holds it).
void CheckValues(const GridScan& s, const FloatTree& tree, const std::string& what,
                 const std::string& quantity, const ErrorSite& site) {
    if (tree.background() != 0) {
        std::ostringstream os;
        os << what << " has background value " << tree.background();
        if (std::isfinite(tree.background()))
            os << ", not 0, so it would fill all space (a level set without its class? "
                  "convert it to a fog volume)";
        else
            os << "; " << quantity << " must be finite, and the background 0";
        site.Fail(os.str());
    }
    if (s.nonFinite > 0)
        site.Fail(what + " has " + std::to_string(s.nonFinite) +
                  " NaN or infinite voxel values; " + quantity + " must be finite");
    if (s.negative > 0) {
        std::ostringstream os;
        os << what << " has " << s.negative << " negative voxel values (down to "
           << s.mostNegative << "); " << quantity << " must be >= 0";
        site.Fail(os.str());
    }
    if (s.support.empty()) site.Fail(what + " is empty: it has no non-zero values");
}

//////////////////////////////////////// Reading a grid

/// Reads the FloatGrid `name`, converting a level set when asked. Throws InputError.
FloatGrid::Ptr ReadFloatGrid(vdb::CheckedFile& file, const std::string& name,
                             bool levelSetToFog, const ErrorSite& site) {
    const std::string what = "grid " + Quoted(name) + " of " + Quoted(file.Path());
    const openvdb::GridBase::Ptr base = vdb::ReadAffineGrid(file, name, what, site);
    FloatGrid::Ptr grid = openvdb::gridPtrCast<FloatGrid>(base);
    if (!grid)
        site.Fail(what + " holds " + base->valueType() +
                  " values; only float grids are supported");
    if (grid->getGridClass() == openvdb::GRID_LEVEL_SET) {
        if (!levelSetToFog)
            site.Fail(what +
                      " is a level set (signed distance), not a density; "
                      "convert it to a fog volume, or set \"level_set_to_fog\": "
                      "true");
        openvdb::tools::sdfToFogVolume(*grid);  // the interior becomes tiles of 1
    }
    return grid;
}

}  // namespace

//////////////////////////////////////// VdbMedium::Impl

/// One role's grid, sampled through its own index-from-world map.
template <typename Sampler>
struct RoleGridT {
    std::string name;  ///< "" = none
    std::optional<Sampler> sampler;
    Affine indexFromWorld;
    /// The trilinear value at the world point p; the background where p maps beyond
    /// int coordinates (a grid of tiny voxels far from the density's box).
    typename Sampler::Value Sample(const Vec3& p) const {
        const Vec3d x = indexFromWorld.Point(p);
        constexpr double kMaxIndex = 2e9;
        if (!(std::abs(x[0]) < kMaxIndex && std::abs(x[1]) < kMaxIndex &&
              std::abs(x[2]) < kMaxIndex))
            return sampler->Grid().background();
        return sampler->Sample(x);
    }
};

using RoleGrid = RoleGridT<GridSampler>;

struct VdbMedium::Impl {
    VdbMediumParams params;
    RoleGrid density, flame, temperature;
    RoleGridT<vdb::Vec3GridSampler> color;
    std::string velocity;  ///< found by name, not read
    std::vector<std::string> notes;
    Affine worldFromIndex, indexFromWorld;  ///< the density's
    RGB sigmaAPerDensity, sigmaSPerDensity, LePerFlame;
    float majorantPerDensity = 0;
    Vec3d supportLo, supportHi;  ///< density index space: non-zero bbox +- 1 voxel
    AABB worldBounds;
    float voxelSize = 0;
    MajorantGrid majorants;
    GridScan densityScan;
    bool flameEmits = false, blackbodyEmits = false;
};

namespace {

/// worldFromIndex of a grid: the scene's transform after the grid's own.
Transform WorldFromIndex(const VdbMediumParams& p, const openvdb::GridBase& grid) {
    return p.sceneTransform * GridWorldFromIndex(grid.transform());
}

/// Lower-case ASCII, for the common names.
std::string Lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// The grid names of the roles: the scene's, or found by common names among the grids
/// that no role names (density first, then temperature, flame, color, and velocity
/// among the vec3 grids).
struct RoleNames {
    std::string density, temperature, flame, color, velocity;
    std::string densityKey, temperatureKey, flameKey, colorKey;
};

/// The velocity grid by its common names among the vec3 grids not taken, or "".
std::string FindVelocity(const vdb::CheckedFile& file,
                         const std::vector<std::string>& taken) {
    std::vector<std::string> vec3;
    for (const std::string& name : file.GridNames())
        if (file.TreeType(name).rfind("Tree_vec3", 0) == 0) vec3.push_back(name);
    const int i = FindVdbRoleGrid(vec3, VdbRole::Velocity, taken);
    return i < 0 ? "" : vec3[size_t(i)];
}

RoleNames ResolveRoles(const vdb::CheckedFile& file, const VdbMediumParams& p) {
    const std::vector<std::string> names = file.GridNames();
    std::vector<std::string> taken;
    for (const VdbGridRef* r : {&p.density, &p.temperature, &p.flame, &p.color})
        if (r->name && !r->name->empty()) taken.push_back(*r->name);
    auto resolve = [&](const VdbGridRef& r, VdbRole role) -> std::string {
        if (r.name) return *r.name;
        const int i = FindVdbRoleGrid(names, role, taken);
        if (i < 0) return "";
        taken.push_back(names[size_t(i)]);
        return names[size_t(i)];
    };
    RoleNames n;
    n.density = resolve(p.density, VdbRole::Density);
    n.temperature = resolve(p.temperature, VdbRole::Temperature);
    n.flame = resolve(p.flame, VdbRole::Flame);
    n.color = resolve(p.color, VdbRole::Color);
    n.velocity = FindVelocity(file, taken);
    n.densityKey = p.density.key;
    n.temperatureKey = p.temperature.key;
    n.flameKey = p.flame.key;
    n.colorKey = p.color.key;
    return n;
}

/// The flame grid: checked as a density is (finite, >= 0, background 0, not empty).
FloatGrid::Ptr ReadFlameGrid(vdb::CheckedFile& file, const std::string& name,
                             const ErrorSite& site) {
    FloatGrid::Ptr grid = ReadFloatGrid(file, name, false, site);
    const GridScan scan = ScanTree(grid->tree());
    CheckValues(scan, grid->tree(), "emission grid " + Quoted(name), "an emission", site);
    return grid;
}

/// The temperature grid: finite values (and background) whose kelvin, scale * value +
/// offset, are >= 0 everywhere. Returns the largest kelvin reached.
FloatGrid::Ptr ReadTemperatureGrid(vdb::CheckedFile& file, const std::string& name,
                                   const VdbMediumParams& p, const ErrorSite& site,
                                   double* maxKelvin) {
    FloatGrid::Ptr grid = ReadFloatGrid(file, name, false, site);
    const std::string what = "temperature grid " + Quoted(name);
    const FloatTree& tree = grid->tree();
    auto kelvin = [&](float v) {
        return double(p.temperatureScale) * v + p.temperatureOffset;
    };
    if (!std::isfinite(tree.background()))
        site.Fail(what + " has background value " + std::to_string(tree.background()) +
                  "; a temperature must be finite");
    uint64_t nonFinite = 0, negative = 0;
    double lowest = kelvin(tree.background());
    *maxKelvin = lowest;
    if (lowest < 0) negative = 1;  // the background fills all space
    for (auto it = tree.cbeginValueAll(); it; ++it) {
        if (!std::isfinite(*it)) {
            nonFinite += it.getVoxelCount();
            continue;
        }
        const double k = kelvin(*it);
        *maxKelvin = std::max(*maxKelvin, k);
        if (k < 0) {
            negative += it.getVoxelCount();
            lowest = std::min(lowest, k);
        }
    }
    if (nonFinite > 0)
        site.Fail(what + " has " + std::to_string(nonFinite) +
                  " NaN or infinite voxel values; a temperature must be finite");
    if (negative > 0) {
        std::ostringstream os;
        os << what << " gives negative kelvin at " << negative << " voxels (down to "
           << lowest << " K, background included)"
           << ": temperature_scale * value + temperature_offset must be >= 0";
        site.Fail(os.str());
    }
    return grid;
}

template <typename GridPtr, typename Role>
void SetRole(const VdbMediumParams& p, GridPtr grid, const std::string& name,
             Role* role) {
    role->name = name;
    role->indexFromWorld = Affine::From(WorldFromIndex(p, *grid).Inverse());
    role->sampler.emplace(std::move(grid));
}

/// Transforms, coefficients, support and world bounds from the validated grids.
void SetGeometry(VdbMedium::Impl* m, const CoordBBox& support) {
    const VdbMediumParams& p = m->params;
    const Transform worldFromIndex = WorldFromIndex(p, m->density.sampler->Grid());
    m->worldFromIndex = Affine::From(worldFromIndex);
    m->indexFromWorld = m->density.indexFromWorld;
    m->voxelSize = float(std::cbrt(std::abs(m->worldFromIndex.Determinant())));
    m->sigmaAPerDensity = p.sigmaAMul * p.densityScale;
    m->sigmaSPerDensity = p.sigmaSMul * p.densityScale;
    m->LePerFlame = p.emissionColor * p.emissionScale;
    // Slack of 1e-5 against float rounding in trilinear interpolation and products.
    m->majorantPerDensity =
        p.densityScale * (p.sigmaAMul + p.sigmaSMul).MaxComponent() * (1 + 1e-5f);
    for (int a = 0; a < 3; ++a) {
        m->supportLo[a] = support.min()[a] - 1.0;
        m->supportHi[a] = support.max()[a] + 1.0;
    }
    for (int i = 0; i < 8; ++i) {
        const Vec3d c((i & 1) ? m->supportHi[0] : m->supportLo[0],
                      (i & 2) ? m->supportHi[1] : m->supportLo[1],
                      (i & 4) ? m->supportHi[2] : m->supportLo[2]);
        const Vec3d w = m->worldFromIndex.Point(c[0], c[1], c[2]);
        m->worldBounds.Expand(Vec3(float(w[0]), float(w[1]), float(w[2])));
    }
    if (p.clipBounds) {
        m->worldBounds.lo = Max(m->worldBounds.lo, p.clipBounds->lo);
        m->worldBounds.hi = Min(m->worldBounds.hi, p.clipBounds->hi);
    }
}

IndexBox ToIndexBox(const CoordBBox& b) {
    return {{b.min().x(), b.min().y(), b.min().z()},
            {b.max().x(), b.max().y(), b.max().z()}};
}

/// Raises the majorants over every positive value of `tree` (voxels and tiles, active
/// or not).
void SplatTree(const FloatTree& tree, MajorantGrid* majorants) {
    for (auto it = tree.cbeginValueAll(); it; ++it)
        if (*it > 0) majorants->Splat(ToIndexBox(it.getBoundingBox()), *it);
}

/// Fails unless the medium's world box is within kMaxWorldCoordinate (a voxel size or
/// an offset in the file's transform can carry it far past the scene's limit).
void CheckWorldExtent(const AABB& b, const ErrorSite& site) {
    for (int a = 0; a < 3; ++a) {
        const float x = std::max(std::abs(b.lo[a]), std::abs(b.hi[a]));
        if (std::abs(b.lo[a]) <= kMaxWorldCoordinate &&
            std::abs(b.hi[a]) <= kMaxWorldCoordinate)
            continue;
        std::ostringstream os;
        os << "the grid reaches "
           << "xyz"[a] << " = " << x << " in world space; coordinates must be within +-"
           << kMaxWorldCoordinate;
        site.Fail(os.str());
    }
}

/// The grids of the roles other than the density, read and checked.
struct OtherGrids {
    FloatGrid::Ptr flame, temperature;
    double maxKelvin = 0;
    vdb::ColorGrid color;
};

OtherGrids ReadOtherRoles(vdb::CheckedFile& file, const RoleNames& roles,
                          const VdbMediumParams& p) {
    OtherGrids g;
    if (!roles.flame.empty())
        g.flame =
            ReadFlameGrid(file, roles.flame, {p.sceneFile, p.jsonPath + roles.flameKey});
    if (!roles.temperature.empty())
        g.temperature = ReadTemperatureGrid(
            file, roles.temperature, p, {p.sceneFile, p.jsonPath + roles.temperatureKey},
            &g.maxKelvin);
    if (!roles.color.empty())
        g.color = vdb::ReadColorGrid(file, roles.color,
                                     {p.sceneFile, p.jsonPath + roles.colorKey});
    return g;
}

/// One load note: kept, and given to params.note (stderr when it has none).
void Note(VdbMedium::Impl* m, const std::string& field, const std::string& text) {
    const std::string line =
        m->params.sceneFile + ": " + m->params.jsonPath + field + ": " + text;
    m->notes.push_back(line);
    if (m->params.note)
        m->params.note(line);
    else
        std::fprintf(stderr, "%s\n", line.c_str());
}

/// The flame, temperature and colour grids as roles of `m`, and the load's notes.
void AttachOtherRoles(VdbMedium::Impl* m, const RoleNames& roles, const OtherGrids& g) {
    const VdbMediumParams& p = m->params;
    // A zero emission scale, colour or intensity emits nothing: integrators then skip
    // the work emission needs (mlt's emission pass, for one). (A flame grid of zeros
    // is refused; a temperature grid may be all 0 K.)
    if (g.flame) {
        SetRole(p, g.flame, roles.flame, &m->flame);
        m->flameEmits = !m->LePerFlame.IsBlack();
    }
    if (g.temperature) {
        SetRole(p, g.temperature, roles.temperature, &m->temperature);
        m->blackbodyEmits = p.blackbodyIntensity > 0 && g.maxKelvin > 0;
    }
    if (g.color.grid) {
        SetRole(p, g.color.grid, roles.color, &m->color);
        const std::string clamped = vdb::ClampNote(g.color, roles.color);
        if (!clamped.empty()) Note(m, roles.colorKey, clamped);
    }
    m->velocity = roles.velocity;
    if (!roles.velocity.empty())
        Note(m, "",
             "velocity grid " + Quoted(roles.velocity) +
                 " is not used (motion blur is not implemented); it was not read");
}

/// The majorant grid's largest cell count for a density of `leaves` leaf nodes: 2^24,
/// or fewer for few leaves, since inside a tile one cell is as tight as many (a
/// density that is one huge tile gets 2^18 cells, 1 MB, not 64 MB).
size_t MajorantCellBudget(size_t leaves) {
    return std::min<size_t>(size_t(1) << 24,
                            std::max<size_t>(size_t(1) << 18, 512 * leaves));
}

}  // namespace

//////////////////////////////////////// Roles

const char* ToString(VdbRole role) {
    switch (role) {
        case VdbRole::Density:
            return "density";
        case VdbRole::Temperature:
            return "temperature";
        case VdbRole::Flame:
            return "flame";
        case VdbRole::Color:
            return "color";
        default:
            return "velocity";
    }
}

const std::vector<std::string>& VdbRoleNames(VdbRole role) {
    static const std::vector<std::string> kDensity{"density", "density_grid"},
        kTemperature{"temperature", "temp"}, kFlame{"flame", "heat", "fuel"},
        kColor{"cd", "color", "colour"}, kVelocity{"vel", "velocity", "v"};
    switch (role) {
        case VdbRole::Density:
            return kDensity;
        case VdbRole::Temperature:
            return kTemperature;
        case VdbRole::Flame:
            return kFlame;
        case VdbRole::Color:
            return kColor;
        default:
            return kVelocity;
    }
}

int FindVdbRoleGrid(const std::vector<std::string>& names, VdbRole role,
                    const std::vector<std::string>& taken) {
    for (const std::string& common : VdbRoleNames(role))
        for (size_t i = 0; i < names.size(); ++i)
            if (Lower(names[i]) == common &&
                std::find(taken.begin(), taken.end(), names[i]) == taken.end())
                return int(i);
    return -1;
}

//////////////////////////////////////// VdbMedium

std::unique_ptr<VdbMedium> VdbMedium::Load(const VdbMediumParams& params) {
    MLT_CHECK(params.phase != nullptr);
    auto m = std::make_unique<Impl>();
    m->params = params;
    std::unique_ptr<vdb::CheckedFile> file =
        vdb::OpenVdbFile(params.file, {params.sceneFile, params.jsonPath + "/file"});
    const RoleNames roles = ResolveRoles(*file, params);
    const ErrorSite gridSite{params.sceneFile, params.jsonPath + roles.densityKey};
    if (roles.density.empty())
        gridSite.Fail("no density grid in " + Quoted(file->Path()) +
                      " (none is named density or density_grid); name it with \"grid\" "
                      "or \"grids\": {\"density\": ...}; the file has " +
                      file->ListGrids());
    // Only the grids of the roles are read (io::File::readGrid by name).
    FloatGrid::Ptr density =
        ReadFloatGrid(*file, roles.density, params.levelSetToFog, gridSite);
    m->densityScan = ScanTree(density->tree());
    CheckValues(m->densityScan, density->tree(), "grid " + Quoted(roles.density),
                "a density", gridSite);
    const OtherGrids others = ReadOtherRoles(*file, roles, params);
    file.reset();  // closes it

    const CoordBBox support = m->densityScan.support;
    SetRole(params, density, roles.density, &m->density);
    SetGeometry(m.get(), support);
    CheckWorldExtent(m->worldBounds, gridSite);
    // Only the density changes sigma_t (the colour splits it between sigma_a and
    // sigma_s; emission adds none), so its majorants bound every role's sigma_t.
    m->majorants = MajorantGrid(ToIndexBox(support),
                                MajorantCellBudget(density->tree().leafCount()));
    SplatTree(density->tree(), &m->majorants);
    AttachOtherRoles(m.get(), roles, others);
    return std::unique_ptr<VdbMedium>(new VdbMedium(std::move(m)));
}

VdbMedium::VdbMedium(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VdbMedium::~VdbMedium() = default;

AABB VdbMedium::Bounds() const { return impl_->worldBounds; }

MediumCoefficients VdbMedium::At(const Vec3& p) const {
    const Impl& m = *impl_;
    if (m.params.clipBounds && !m.params.clipBounds->Contains(p)) return {};
    const float d = m.density.Sample(p);
    MediumCoefficients c;
    c.sigma_a = m.sigmaAPerDensity * d;
    c.sigma_s = m.sigmaSPerDensity * d;
    // A medium emits where its own density is > 0 only: an ambient temperature (a
    // temperature background) does not light up space, nor other media there.
    if (d == 0) return c;
    if (m.color.sampler) {
        // The colour moves (1 - color) of sigma_s into sigma_a: sigma_t is unchanged.
        const openvdb::Vec3s col = m.color.Sample(p);
        const RGB tint(col[0], col[1], col[2]);
        c.sigma_a += c.sigma_s * (RGB(1) - tint);
        c.sigma_s *= tint;
    }
    if (m.flameEmits) c.Le = m.LePerFlame * m.flame.Sample(p);
    if (m.blackbodyEmits) {
        const float kelvin = m.params.temperatureScale * m.temperature.Sample(p) +
                             m.params.temperatureOffset;
        c.Le += BlackbodyRadiance(kelvin) * m.params.blackbodyIntensity;
    }
    return c;
}

void VdbMedium::AppendSpans(const Ray& ray, float tMin, float tMax,
                            std::vector<MediumSpan>* spans) const {
    const Impl& m = *impl_;
    if (!IsFinite(ray.o) || !IsFinite(ray.d)) return;  // the DDA needs finite rays
    double t0 = tMin, t1 = tMax;
    if (m.params.clipBounds &&
        !ClipToBox(ToVec3d(ray.o), ToVec3d(ray.d), ToVec3d(m.params.clipBounds->lo),
                   ToVec3d(m.params.clipBounds->hi), &t0, &t1))
        return;
    // Index space keeps the ray's parameter t: the direction is not renormalised.
    const Vec3d o = m.indexFromWorld.Point(ray.o), d = m.indexFromWorld.Vector(ray.d);
    if (!ClipToBox(o, d, m.supportLo, m.supportHi, &t0, &t1)) return;
    const size_t first = spans->size();
    m.majorants.March(o.asPointer(), d.asPointer(), t0, t1, m.majorantPerDensity, spans);
    if (spans->size() == first) return;
    // Widen the outer ends by one float ulp against the rounding of t to float.
    MediumSpan& front = (*spans)[first];
    front.t0 = std::max(std::nextafter(front.t0, -kInfinity), tMin);
    spans->back().t1 = std::min(std::nextafter(spans->back().t1, kInfinity), tMax);
}

const PhaseFunction& VdbMedium::Phase() const { return *impl_->params.phase; }

float VdbMedium::VoxelSize() const { return impl_->voxelSize; }

bool VdbMedium::Emits() const { return impl_->flameEmits || impl_->blackbodyEmits; }

const std::string& VdbMedium::DensityGrid() const { return impl_->density.name; }
const std::string& VdbMedium::FlameGrid() const { return impl_->flame.name; }
const std::string& VdbMedium::TemperatureGrid() const { return impl_->temperature.name; }
const std::string& VdbMedium::ColorGrid() const { return impl_->color.name; }
const std::string& VdbMedium::VelocityGrid() const { return impl_->velocity; }
const std::vector<std::string>& VdbMedium::Notes() const { return impl_->notes; }

int VdbMedium::MacroCellVoxels() const { return impl_->majorants.CellVoxels(); }

size_t VdbMedium::MacroCellCount() const { return impl_->majorants.CellCount(); }

std::string VdbMedium::ToString() const {
    const Impl& m = *impl_;
    std::ostringstream os;
    os << "VdbMedium{file=" << m.params.file << " grid=" << m.density.name
       << " voxel_size=" << m.voxelSize
       << " active_voxels=" << m.density.sampler->Grid().activeVoxelCount()
       << " value_range=[" << m.densityScan.activeMin << ", " << m.densityScan.activeMax
       << "]"
       << " density_scale=" << m.params.densityScale
       << " sigma_a_mul=" << m.params.sigmaAMul << " sigma_s_mul=" << m.params.sigmaSMul;
    if (!m.flame.name.empty())
        os << " flame_grid=" << m.flame.name
           << " emission_scale=" << m.params.emissionScale;
    if (!m.temperature.name.empty())
        os << " temperature_grid=" << m.temperature.name
           << " temperature_scale=" << m.params.temperatureScale
           << " temperature_offset=" << m.params.temperatureOffset
           << " blackbody_intensity=" << m.params.blackbodyIntensity;
    if (!m.color.name.empty()) os << " color_grid=" << m.color.name;
    if (!m.velocity.empty()) os << " velocity_grid=" << m.velocity << " (not used)";
    os << " bounds=" << m.worldBounds << " phase=" << m.params.phase->ToString() << "}";
    return os.str();
}

}  // namespace mlt
