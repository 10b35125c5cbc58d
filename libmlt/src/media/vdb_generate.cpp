// Writing .vdb files: procedural fog volumes and grids from a function.
// One of the few translation units that include OpenVDB (docs/design.md,
// "Third-party libraries").

#include "mlt/media/vdb_generate.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "vdb_write.h"

namespace mlt {
namespace {

using openvdb::FloatGrid;
using openvdb::Vec3d;

//////////////////////////////////////// Deterministic noise

/// A well-mixed 32-bit hash of a lattice point (murmur3's finaliser over a linear mix).
uint32_t HashLattice(int x, int y, int z, uint32_t seed) {
    uint32_t h = seed ^ (uint32_t(x) * 0x8da6b343u) ^ (uint32_t(y) * 0xd8163841u) ^
                 (uint32_t(z) * 0xcb1ab31fu);
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

/// Value noise in [-1, 1]: random lattice values, quintic (C2) interpolation.
double ValueNoise(const Vec3d& p, uint32_t seed) {
    const int x0 = int(std::floor(p[0])), y0 = int(std::floor(p[1])),
              z0 = int(std::floor(p[2]));
    double w[3];
    for (int a = 0; a < 3; ++a) {
        const double f = p[a] - std::floor(p[a]);
        w[a] = f * f * f * (f * (f * 6 - 15) + 10);
    }
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
        const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
        const double v =
            HashLattice(x0 + dx, y0 + dy, z0 + dz, seed) * (2.0 / 4294967295.0) - 1;
        sum +=
            v * (dx ? w[0] : 1 - w[0]) * (dy ? w[1] : 1 - w[1]) * (dz ? w[2] : 1 - w[2]);
    }
    return sum;
}

/// Fractal sum of `octaves` noise layers (lacunarity 2.03, gain 0.5), in [-1, 1].
double Fbm(const Vec3d& p, int octaves, uint32_t seed) {
    double sum = 0, amplitude = 1, norm = 0, frequency = 1;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * ValueNoise(p * frequency, seed + 101 * o);
        norm += amplitude;
        amplitude *= 0.5;
        frequency *= 2.03;
    }
    return sum / norm;
}

double SmoothStep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

constexpr uint32_t kSeed = 0x6d6c7431u;  // fixed: the assets must not change
/// Smaller values are left out (as half floats they would round to almost nothing).
constexpr float kMinDensity = 1.0f / 1024;

//////////////////////////////////////// The volumes (world point -> density)

/// A cumulus: a sphere displaced by low-frequency noise, soft edge, flattened base.
double CloudDensity(const Vec3d& p) {
    const double radius = 0.6 + 0.28 * Fbm(p * 1.7, 5, kSeed);
    const double edge = SmoothStep((radius - p.length()) / 0.18);
    const double base = SmoothStep((p[1] + 0.35) / 0.15);
    if (edge * base <= 0) return 0;
    return edge * base * (0.6 + 0.4 * Fbm(p * 5 + Vec3d(3.1, 1.7, 5.3), 3, kSeed + 7));
}

/// A column rising along y from y = 0, widening, its axis twisting about y, with
/// turbulence that grows with height and density that falls with it.
double PlumeDensity(const Vec3d& p) {
    const double h = p[1] / 2;  // height in [0, 1]
    const double angle = 2 * M_PI * 1.3 * h;
    const double cx = 0.08 * h * std::sin(angle), cz = 0.08 * h * std::cos(angle);
    const double turbulence = 0.03 + 0.12 * h;
    const double qx = p[0] + turbulence * Fbm(p * 3, 4, kSeed + 11);
    const double qz = p[2] + turbulence * Fbm(p * 3, 4, kSeed + 23);
    const double radius = 0.05 + 0.25 * h;
    const double dist = std::hypot(qx - cx, qz - cz);
    const double core = SmoothStep((radius - dist) / (0.6 * radius));
    if (core <= 0) return 0;
    const double fade = SmoothStep(h / 0.03) * SmoothStep((1 - h) / 0.2);
    return core * fade * (1 - 0.6 * h) * (0.7 + 0.3 * Fbm(p * 9, 3, kSeed + 37));
}

/// A billowing smoke column rising from a small source at y = 0: the column widens
/// with height and leans with a slow drift, its surface is displaced by large puffs,
/// and turbulence (a noise warp of the domain) grows with height; inside it, wisps
/// and gaps thin out towards a ragged, fading top.
double SmokeDensity(const Vec3d& p) {
    const double h = p[1] / 1.8;  // height in [0, 1]
    const double warp = 0.02 + 0.2 * h;
    const Vec3d q =
        p + warp * Vec3d(Fbm(p * 2.5, 4, kSeed + 41), 0.5 * Fbm(p * 2.5, 4, kSeed + 43),
                         Fbm(p * 2.5, 4, kSeed + 47));
    const double drift = Fbm(Vec3d(0, q[1] * 1.2, 0), 2, kSeed + 53);
    const double cx = 0.12 * h * h + 0.08 * h * drift;
    const double cz = 0.06 * h * Fbm(Vec3d(7, q[1] * 1.2, 0), 2, kSeed + 59);
    const double puffs = 1 + 0.9 * Fbm(q * Vec3d(2.4, 1.8, 2.4), 4, kSeed + 61);
    const double radius = (0.05 + 0.34 * std::pow(h, 0.8)) * puffs;
    const double dist = std::hypot(q[0] - cx, q[2] - cz);
    const double body = SmoothStep((radius - dist) / (0.4 * radius + 0.01));
    if (body <= 0) return 0;
    const double top = 0.85 + 0.35 * Fbm(q * 2.5, 3, kSeed + 67);
    const double fade = SmoothStep(h / 0.02) * SmoothStep((top - h) / 0.3);
    const double wisps = SmoothStep((Fbm(q * 6, 4, kSeed + 71) + 0.2) / 0.4);
    return body * fade * (1 - 0.5 * h) * (0.2 + 0.8 * wisps);
}

/// The world box of each kind; its longest side holds `resolution` voxels.
void WorldBox(ProceduralVolume kind, Vec3d* lo, Vec3d* hi) {
    switch (kind) {
        case ProceduralVolume::Cloud:
            *lo = Vec3d(-1), *hi = Vec3d(1);
            return;
        case ProceduralVolume::Plume:
            *lo = {-0.5, 0, -0.5}, *hi = {0.5, 2, 0.5};
            return;
        case ProceduralVolume::Smoke:
            *lo = {-0.6, 0, -0.6}, *hi = {0.6, 1.8, 0.6};
            return;
        default:
            *lo = Vec3d(-0.5), *hi = Vec3d(0.5);
            return;
    }
}

double Density(ProceduralVolume kind, const Vec3d& p, const Vec3d& lo, const Vec3d& hi) {
    switch (kind) {
        case ProceduralVolume::Cloud:
            return CloudDensity(p);
        case ProceduralVolume::Plume:
            return PlumeDensity(p);
        case ProceduralVolume::Smoke:
            return SmokeDensity(p);
        case ProceduralVolume::Box:
            return 1;
        case ProceduralVolume::Slab:
            return (p[1] - lo[1]) / (hi[1] - lo[1]);
    }
    return 0;
}

const char* KindName(ProceduralVolume kind) {
    switch (kind) {
        case ProceduralVolume::Cloud:
            return "cloud";
        case ProceduralVolume::Plume:
            return "plume";
        case ProceduralVolume::Smoke:
            return "smoke";
        case ProceduralVolume::Box:
            return "box";
        default:
            return "slab";
    }
}

//////////////////////////////////////// Writing

openvdb::math::Transform::Ptr ToVdbTransform(const Transform& t) {
    if (t.m(3, 0) != 0 || t.m(3, 1) != 0 || t.m(3, 2) != 0 || t.m(3, 3) != 1)
        throw std::invalid_argument("WriteVdbFromFunction: the transform is not affine");
    openvdb::Mat4d m;  // OpenVDB multiplies row vectors: the transpose
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = t.m(c, r);
    return openvdb::math::Transform::createLinearTransform(m);
}

FloatGrid::Ptr GridFromFunction(const std::array<int, 3>& dims,
                                const openvdb::math::Transform::Ptr& xform,
                                const VdbGridSpec& spec) {
    const float band =
        spec.asLevelSet ? float(3 * std::cbrt(xform->voxelVolume())) : 0.0f;
    FloatGrid::Ptr grid = NewFloatGrid(spec.asLevelSet ? band : spec.background);
    auto acc = grid->getAccessor();
    for (int k = 0; k < dims[2] && spec.value; ++k)
        for (int j = 0; j < dims[1]; ++j)
            for (int i = 0; i < dims[0]; ++i) {
                const float v = spec.value(i, j, k);
                const bool keep =
                    spec.asLevelSet ? std::abs(v) < band : !(v == spec.background);
                if (keep) acc.setValueOn(openvdb::Coord(i, j, k), v);
            }
    if (spec.asLevelSet) openvdb::tools::signedFloodFill(grid->tree());
    for (const VdbTile& t : spec.tiles)
        grid->tree().addTile(openvdb::Index(t.level),
                             openvdb::Coord(t.ijk[0], t.ijk[1], t.ijk[2]), t.value, true);
    grid->setGridClass(spec.asLevelSet ? openvdb::GRID_LEVEL_SET
                                       : openvdb::GRID_FOG_VOLUME);
    return grid;
}

openvdb::Vec3SGrid::Ptr Vec3GridFromFunction(const std::array<int, 3>& dims,
                                             const VdbGridSpec& spec) {
    using openvdb::Vec3s;
    const Vec3s background =
        spec.vec3Background ? Vec3s((*spec.vec3Background)[0], (*spec.vec3Background)[1],
                                    (*spec.vec3Background)[2])
                            : Vec3s(spec.background);
    auto value = [&](int i, int j, int k) {
        if (spec.vec3Value) {
            const std::array<float, 3> v = spec.vec3Value(i, j, k);
            return Vec3s(v[0], v[1], v[2]);
        }
        return spec.value ? Vec3s(spec.value(i, j, k)) : background;
    };
    openvdb::Vec3SGrid::Ptr grid = NewVec3Grid(background);
    auto acc = grid->getAccessor();
    for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
            for (int i = 0; i < dims[0]; ++i) {
                const Vec3s v = value(i, j, k);
                // Bitwise: NaN values are kept (for tests of the loaders' checks).
                if (std::memcmp(&v, &background, sizeof v) != 0)
                    acc.setValueOn(openvdb::Coord(i, j, k), v);
            }
    for (const VdbTile& t : spec.tiles)
        grid->tree().addTile(openvdb::Index(t.level),
                             openvdb::Coord(t.ijk[0], t.ijk[1], t.ijk[2]), Vec3s(t.value),
                             true);
    return grid;
}

openvdb::GridBase::Ptr GridOfSpec(const std::array<int, 3>& dims,
                                  const openvdb::math::Transform::Ptr& xform,
                                  const VdbGridSpec& spec) {
    openvdb::GridBase::Ptr grid;
    if (spec.asVec3 || spec.vec3Value)
        grid = Vec3GridFromFunction(dims, spec);
    else
        grid = GridFromFunction(dims, xform, spec);
    grid->setTransform(xform->copy());
    grid->setName(spec.name);
    grid->setSaveFloatAsHalf(spec.half);
    return grid;
}

}  // namespace

double FractalNoise(const std::array<double, 3>& p, int octaves, uint32_t seed) {
    return Fbm(Vec3d(p[0], p[1], p[2]), octaves, seed);
}

void WriteProceduralVolume(ProceduralVolume kind, int resolution,
                           const std::string& path) {
    if (resolution < 2 || resolution > 1024)
        throw std::invalid_argument("resolution must be in [2, 1024]");
    Vec3d lo, hi;
    WorldBox(kind, &lo, &hi);
    const Vec3d size = hi - lo;
    const double voxel = std::max({size[0], size[1], size[2]}) / resolution;
    int dims[3];
    for (int a = 0; a < 3; ++a) dims[a] = int(std::lround((hi[a] - lo[a]) / voxel));

    FloatGrid::Ptr grid = NewFloatGrid(0.0f);
    auto acc = grid->getAccessor();
    for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
            for (int i = 0; i < dims[0]; ++i) {
                const Vec3d p = lo + Vec3d(i + 0.5, j + 0.5, k + 0.5) * voxel;
                const float v = float(std::clamp(Density(kind, p, lo, hi), 0.0, 1.0));
                if (v >= kMinDensity) acc.setValueOn(openvdb::Coord(i, j, k), v);
            }
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
    grid->transform().postTranslate(lo + Vec3d(0.5 * voxel));
    grid->setName("density");
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    grid->setSaveFloatAsHalf(true);
    grid->insertMeta("mlt_kind", openvdb::StringMetadata(KindName(kind)));
    grid->insertMeta("mlt_resolution", openvdb::Int32Metadata(resolution));
    WriteVdbGrids(path, {grid});
}

void WriteVdbFromFunctions(const std::string& path, const std::array<int, 3>& dims,
                           const Transform& indexToWorld,
                           const std::vector<VdbGridSpec>& grids) {
    openvdb::GridPtrVec vdbGrids;
    for (const VdbGridSpec& spec : grids) {
        const openvdb::math::Transform::Ptr xform =
            ToVdbTransform(spec.indexToWorld ? *spec.indexToWorld : indexToWorld);
        vdbGrids.push_back(GridOfSpec(spec.dims ? *spec.dims : dims, xform, spec));
    }
    WriteVdbGrids(path, vdbGrids);
}

void WriteVdbFromFunction(const std::string& path, const std::string& gridName,
                          const std::array<int, 3>& dims, const Transform& indexToWorld,
                          const std::function<float(int i, int j, int k)>& value,
                          bool asLevelSet) {
    WriteVdbFromFunctions(path, dims, indexToWorld, {{gridName, value, asLevelSet}});
}

void WriteVdbVoxels(const std::string& path, const std::string& gridName,
                    const std::vector<VdbVoxel>& voxels, float background) {
    openvdb::initialize();
    FloatGrid::Ptr grid = NewFloatGrid(background);
    auto acc = grid->getAccessor();
    for (const VdbVoxel& v : voxels)
        acc.setValueOn(openvdb::Coord(v.ijk[0], v.ijk[1], v.ijk[2]), v.value);
    grid->setName(gridName);
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    WriteVdbGrids(path, {grid});
}

}  // namespace mlt
