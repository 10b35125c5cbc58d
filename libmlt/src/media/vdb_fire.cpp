// WriteFireVolume: a procedural campfire with density, temperature, flame and colour
// grids of different voxel sizes and placements. One of the translation units that
// include OpenVDB (docs/design.md).

#include "mlt/media/vdb_fire.h"

#include <openvdb/openvdb.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "mlt/media/vdb_generate.h"
#include "vdb_write.h"

namespace mlt {
namespace {

using openvdb::Vec3d;

constexpr uint32_t kFireSeed = 0x66697265u;  // fixed: the asset must not change
constexpr double kFlameTop = 0.8;            // the tallest tongue's tip, world y
constexpr double kSmokeTop = 2.0;
/// Smaller densities and flames are left out (as half floats they would round to
/// almost nothing).
constexpr float kMinValue = 1.0f / 1024;

double Noise(const Vec3d& p, int octaves, uint32_t k) {
    return FractalNoise({p[0], p[1], p[2]}, octaves, kFireSeed + k);
}

double SmoothStep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

/// Tongues of flame over a disc of radius 0.24: each spot of the disc has its own
/// height (noise over x and z, tallest at the centre), the domain bends and flickers
/// with height, and the brightness breaks up into wisps.
double Flame(const Vec3d& p) {
    if (p[1] <= 0 || p[1] >= kFlameTop) return 0;
    const double h = p[1] / kFlameTop;
    const Vec3d bend =
        Vec3d(Noise(p * Vec3d(4, 2, 4), 3, 1), 0, Noise(p * Vec3d(4, 2, 4), 3, 2));
    const Vec3d q = p + (0.02 + 0.08 * h) * bend;
    const double d = std::hypot(q[0], q[2]);
    const double disc = 1 - (d / 0.24) * (d / 0.24);
    if (disc <= 0) return 0;
    const double spot = Noise(Vec3d(q[0] * 6, q[1] * 1.2, q[2] * 6), 3, 3);
    const double top = kFlameTop * (0.3 + 0.7 * SmoothStep(0.5 + 0.9 * spot)) * disc;
    const double body = SmoothStep((top - q[1]) / (0.3 * top + 0.01));
    const double base = SmoothStep(p[1] / 0.03) * SmoothStep(disc / 0.15);
    return body * base * (0.55 + 0.45 * Noise(q * Vec3d(10, 5, 10), 3, 4));
}

/// Thousands of kelvin: a smooth hot core over the flames, cooling above them.
double Temperature(const Vec3d& p) {
    const double d = std::hypot(p[0], p[2]);
    const double width = 0.15 + 0.1 * std::max(0.0, p[1]) / kSmokeTop;
    const double cooling = std::exp(-std::max(0.0, p[1] - 0.4) / 0.3);
    const double t = 2.1 * std::exp(-(d / width) * (d / width)) * cooling *
                     SmoothStep(p[1] / 0.04) * (0.85 + 0.15 * Noise(p * 4, 2, 5));
    return t >= 0.05 ? t : 0;
}

/// The smoke column over the flames: widening, leaning, billowing, thinning out
/// towards a ragged top (as mlt-vdbgen smoke, from y = 0.45 up).
double Smoke(const Vec3d& p) {
    const double s = (p[1] - 0.45) / (kSmokeTop - 0.45);  // height in the column
    if (s <= -0.2 || s >= 1) return 0;
    const double warp = 0.03 + 0.18 * std::max(0.0, s);
    const Vec3d q = p + warp * Vec3d(Noise(p * 2.5, 4, 6), 0.5 * Noise(p * 2.5, 4, 7),
                                     Noise(p * 2.5, 4, 8));
    const double cx = 0.1 * s * std::abs(s), cz = 0.04 * s * Noise(q * 1.2, 2, 9);
    const double sp = std::max(0.0, s);
    const double radius = (0.1 + 0.27 * std::pow(sp, 0.8)) *
                          (1 + 0.8 * Noise(q * Vec3d(2.4, 1.8, 2.4), 4, 10));
    const double dist = std::hypot(q[0] - cx, q[2] - cz);
    const double body = SmoothStep((radius - dist) / (0.4 * radius + 0.01));
    if (body <= 0) return 0;
    const double top = 0.85 + 0.3 * Noise(q * 2.5, 3, 11);
    const double fade = SmoothStep((p[1] - 0.4) / 0.35) * SmoothStep((top - s) / 0.3);
    const double wisps = SmoothStep((Noise(q * 6, 4, 12) + 0.2) / 0.4);
    return 0.8 * body * fade * (1 - 0.4 * sp) * (0.25 + 0.75 * wisps);
}

/// Soot in the flames (where they glow, emission needs density) and the smoke.
double Density(const Vec3d& p) {
    const double d = std::hypot(p[0], p[2]);
    const double soot = 0.12 * SmoothStep((0.27 - d) / 0.08) *
                        SmoothStep((0.9 - p[1]) / 0.2) * SmoothStep(p[1] / 0.02);
    return std::max(soot, Smoke(p));
}

/// Light grey at the base to a sooty grey-brown near the top.
openvdb::Vec3s SmokeColour(const Vec3d& p) {
    const double t = SmoothStep((p[1] - 0.5) / 1.1);
    const Vec3d low(0.78, 0.76, 0.72), high(0.30, 0.25, 0.20);
    const Vec3d c = low + (high - low) * t;
    return openvdb::Vec3s(float(c[0]), float(c[1]), float(c[2]));
}

/// One grid's lattice: voxel size and the world box its voxel centres cover, offset
/// by `shift` voxels off the origin's lattice.
struct Lattice {
    double voxel;
    Vec3d lo, hi;
    double shift = 0;
    openvdb::math::Transform::Ptr Xform() const {
        auto xform = openvdb::math::Transform::createLinearTransform(voxel);
        xform->postTranslate(lo + Vec3d((0.5 + shift) * voxel));
        return xform;
    }
    int Count(int axis) const { return int(std::ceil((hi[axis] - lo[axis]) / voxel)); }
};

/// Calls `f(ijk, world point)` at every voxel centre of `l`.
void ForEachVoxel(const Lattice& l,
                  const std::function<void(const openvdb::Coord&, const Vec3d&)>& f) {
    const openvdb::math::Transform::Ptr xform = l.Xform();
    for (int k = 0; k < l.Count(2); ++k)
        for (int j = 0; j < l.Count(1); ++j)
            for (int i = 0; i < l.Count(0); ++i)
                f(openvdb::Coord(i, j, k), xform->indexToWorld(openvdb::Coord(i, j, k)));
}

openvdb::FloatGrid::Ptr ScalarGrid(const char* name, const Lattice& l,
                                   const std::function<double(const Vec3d&)>& value) {
    auto grid = NewFloatGrid(0.0f);
    auto acc = grid->getAccessor();
    ForEachVoxel(l, [&](const openvdb::Coord& ijk, const Vec3d& p) {
        const float v = float(std::clamp(value(p), 0.0, 1e6));
        if (v >= kMinValue) acc.setValueOn(ijk, v);
    });
    grid->setTransform(l.Xform());
    grid->setName(name);
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    grid->setSaveFloatAsHalf(true);
    return grid;
}

openvdb::Vec3SGrid::Ptr ColourGrid(const Lattice& l) {
    auto grid = NewVec3Grid(openvdb::Vec3s(0));
    auto acc = grid->getAccessor();
    ForEachVoxel(l, [&](const openvdb::Coord& ijk, const Vec3d& p) {
        acc.setValueOn(ijk, SmokeColour(p));
    });
    grid->setTransform(l.Xform());
    grid->setName("Cd");
    grid->setSaveFloatAsHalf(true);
    return grid;
}

}  // namespace

void WriteFireVolume(int resolution, const std::string& path) {
    if (resolution < 8 || resolution > 512)
        throw std::invalid_argument("resolution must be in [8, 512]");
    openvdb::initialize();
    const double voxel = kSmokeTop / resolution;
    const Lattice smoke{voxel, {-0.5, 0, -0.5}, {0.5, kSmokeTop, 0.5}};
    const Lattice hot{2 * voxel, {-0.45, 0, -0.45}, {0.45, 1.6, 0.45}, 0.25};
    const Lattice flames{voxel / 2, {-0.3, 0, -0.3}, {0.3, kFlameTop, 0.3}};
    const Lattice colour{2 * voxel, smoke.lo, smoke.hi};
    openvdb::GridPtrVec grids = {ScalarGrid("density", smoke, Density),
                                 ScalarGrid("temperature", hot, Temperature),
                                 ScalarGrid("flame", flames, Flame), ColourGrid(colour)};
    for (const auto& g : grids) {
        g->insertMeta("mlt_kind", openvdb::StringMetadata("fire"));
        g->insertMeta("mlt_resolution", openvdb::Int32Metadata(resolution));
    }
    WriteVdbGrids(path, grids);
}

}  // namespace mlt
