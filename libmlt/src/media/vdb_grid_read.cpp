// Reading role grids with errors at their JSON fields; the colour grid's clamp.

#include "vdb_grid_read.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mlt::vdb {

std::unique_ptr<CheckedFile> OpenVdbFile(const std::string& path, const ErrorSite& site) {
    try {
        return std::make_unique<CheckedFile>(path, /*needGrids=*/false);
    } catch (const ReadError& e) {
        if (e.kind == ReadError::Kind::NoSuchFile)
            site.Fail("cannot open VDB file " + Quoted(path) + ": " + e.what());
        site.Fail("cannot read VDB file " + Quoted(path) + ": " + e.what());
    }
}

openvdb::GridBase::Ptr ReadAffineGrid(CheckedFile& file, const std::string& name,
                                      const std::string& what, const ErrorSite& site) {
    if (!file.HasGrid(name))
        site.Fail("no grid named " + Quoted(name) + " in " + Quoted(file.Path()) +
                  "; the file has " + file.ListGrids());
    openvdb::GridBase::Ptr base;
    try {
        base = file.ReadGrid(name);
    } catch (const ReadError& e) {
        if (e.kind == ReadError::Kind::Damaged)
            site.Fail(Quoted(file.Path()) + " is " + e.what());
        site.Fail("cannot read " + what + ": " + e.what());
    }
    if (!base->transform().isLinear())
        site.Fail(what +
                  " has a frustum (non-affine) transform; only affine "
                  "index-to-world maps are supported");
    return base;
}

namespace {

bool Finite(const openvdb::Vec3s& v) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

/// `v` clamped to [0, 1] per channel; true when a channel was outside.
bool Clamp01(openvdb::Vec3s* v, ColorGrid* c) {
    bool outside = false;
    for (int a = 0; a < 3; ++a) {
        const float x = (*v)[a];
        if (x >= 0 && x <= 1) continue;
        outside = true;
        c->lowest = std::min(c->lowest, x);
        c->highest = std::max(c->highest, x);
        (*v)[a] = std::clamp(x, 0.0f, 1.0f);
    }
    return outside;
}

}  // namespace

ColorGrid ReadColorGrid(CheckedFile& file, const std::string& name,
                        const ErrorSite& site) {
    const std::string what = "colour grid " + Quoted(name) + " of " + Quoted(file.Path());
    ColorGrid c;
    const openvdb::GridBase::Ptr base = ReadAffineGrid(file, name, what, site);
    c.grid = openvdb::gridPtrCast<openvdb::Vec3SGrid>(base);
    if (!c.grid)
        site.Fail(what + " holds " + base->valueType() +
                  " values; a colour grid must hold vec3s (RGB) values");
    openvdb::Vec3STree& tree = c.grid->tree();
    openvdb::Vec3s background = tree.background();
    uint64_t nonFinite = Finite(background) ? 0 : 1;
    for (auto it = tree.cbeginValueAll(); it; ++it)
        if (!Finite(*it)) nonFinite += it.getVoxelCount();
    if (nonFinite > 0)
        site.Fail(what + " has " + std::to_string(nonFinite) +
                  " NaN or infinite values (background included); a colour must be "
                  "finite");
    // Every value, tiles and inactive ones included: trilinear interpolation reads them.
    // Inactive values equal to the background are the background, counted apart.
    for (auto it = tree.beginValueAll(); it; ++it) {
        openvdb::Vec3s v = *it;
        if (!Clamp01(&v, &c)) continue;
        if (it.isValueOn() || *it != background) c.clampedVoxels += it.getVoxelCount();
        it.setValue(v);
    }
    if (Clamp01(&background, &c)) {
        c.clampedBackground = true;
        tree.root().setBackground(background, /*updateChildNodes=*/true);
    }
    return c;
}

std::string ClampNote(const ColorGrid& c, const std::string& name) {
    if (c.clampedVoxels == 0 && !c.clampedBackground) return "";
    std::ostringstream os;
    os << "colour grid " << Quoted(name) << " has ";
    if (c.clampedVoxels > 0) os << c.clampedVoxels << " voxel values";
    if (c.clampedVoxels > 0 && c.clampedBackground) os << " and ";
    if (c.clampedBackground) os << "its background";
    os << " outside [0, 1] (from " << c.lowest << " to " << c.highest
       << "), clamped to [0, 1]";
    return os.str();
}

}  // namespace mlt::vdb
