// A shape's `transform`: scale, then rotate (degrees about x, then y, then z), then
// translate; or a 4x4 row-major affine `matrix` instead.

#include <algorithm>
#include <array>
#include <stdexcept>

#include "json_scene.h"

namespace mlt::json {
namespace {

Transform ParseMatrix(const Value& value) {
    std::vector<double> v = value.Numbers(16);
    if (v[12] != 0 || v[13] != 0 || v[14] != 0 || v[15] != 1)
        value.Fail(
            "the last row must be [0, 0, 0, 1] (only affine transforms are supported)");
    // Singular or so close to it that normals and inverse rays would be meaningless.
    double det = v[0] * (v[5] * v[10] - v[6] * v[9]) -
                 v[1] * (v[4] * v[10] - v[6] * v[8]) + v[2] * (v[4] * v[9] - v[5] * v[8]);
    double largest = 0;
    for (int i : {0, 1, 2, 4, 5, 6, 8, 9, 10})
        largest = std::max(largest, std::abs(v[i]));
    if (!(std::abs(det) > 1e-12 * largest * largest * largest))
        value.Fail("the matrix is singular (its determinant is " + FormatNumber(det) +
                   ")");
    std::array<double, 16> m;
    std::copy(v.begin(), v.end(), m.begin());
    try {
        return Transform(m);
    } catch (const std::invalid_argument&) {
        value.Fail("the matrix is singular");
    }
}

Transform ParseComponents(Object& o) {
    Transform t;
    if (std::optional<Value> scale = o.Find("scale")) {
        Vec3 s = scale->Vector3(true);
        if (!(s.x != 0 && s.y != 0 && s.z != 0))
            scale->Fail(
                "must be non-zero on every axis (the transform would be singular)");
        t = Transform::Scale(s);
    }
    if (std::optional<Value> rotate = o.Find("rotate")) {
        Vec3 degrees = rotate->Vector3();
        for (int axis = 0; axis < 3; ++axis)
            t = Transform::RotateAxis(axis, degrees[axis]) * t;
    }
    if (std::optional<Value> translate = o.Find("translate"))
        t = Transform::Translate(translate->Vector3()) * t;
    return t;
}

}  // namespace

Transform ParseTransform(const Value& value) {
    Object o(value);
    std::optional<Value> matrix = o.Find("matrix");
    // Ask for all three (no short-circuit), so that each counts as a known key.
    bool hasScale = o.Find("scale").has_value(), hasRotate = o.Find("rotate").has_value(),
         hasTranslate = o.Find("translate").has_value();
    bool components = hasScale || hasRotate || hasTranslate;
    o.RejectUnknownKeys();
    if (matrix && components)
        value.Fail("give either 'matrix' or 'scale'/'rotate'/'translate', not both");
    return matrix ? ParseMatrix(*matrix) : ParseComponents(o);
}

}  // namespace mlt::json
