#pragma once
/// Wavefront OBJ meshes, through tinyobjloader (included only in obj_loader.cpp).

#include <string>

#include "mlt/core/transform.h"
#include "mlt/geometry/shape.h"

namespace mlt {

/// Loads every shape of the OBJ file at `path` into one triangle mesh (polygons are
/// triangulated; normals, texture coordinates and materials are ignored) and applies
/// `toWorld` to its positions. When `toWorld` swaps handedness the winding of each
/// triangle is reversed, so that front faces stay front faces. Thread-safe.
/// Throws InputError(path, "", message) if the file cannot be opened or parsed, if a
/// face refers to a missing vertex, or if the file holds no triangle.
TriangleMesh LoadObj(const std::string& path, const Transform& toWorld);

}  // namespace mlt
