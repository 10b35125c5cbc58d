// The `shapes` section: obj meshes, quads, boxes and spheres, each with a material, an
// optional emission (an area light) and an optional transform.

#include <filesystem>

#include "json_scene.h"

namespace mlt::json {
namespace {

std::string ResolvePath(const std::string& file, const std::string& directory) {
    std::filesystem::path p(file);
    if (!p.is_absolute() && !directory.empty()) p = std::filesystem::path(directory) / p;
    return p.lexically_normal().string();
}

/// `material` must name an entry of `materials`.
void ParseMaterialRef(Object& o, const std::map<std::string, MaterialDesc>& materials,
                      ShapeDesc* s) {
    Value ref = o.Require("material");
    s->material = ref.String();
    s->materialLoc = ref.Loc();
    if (materials.count(s->material)) return;
    if (materials.empty())
        ref.Fail("unknown material '" + s->material + "' (no materials are defined)");
    std::vector<std::string> names;
    for (const auto& entry : materials) names.push_back(entry.first);
    std::string closest = ClosestMatch(s->material, names);
    ref.Fail("unknown material '" + s->material + "'" +
             (closest.empty() ? "" : "; did you mean '" + closest + "'?") +
             " (known: " + JoinList(names) + ")");
}

/// The in-plane axes of a quad (docs/scene-format.md): an explicit `u` made orthogonal
/// to the normal, with v = normal x u; otherwise the two world axes other than the
/// normal's dominant one (ties go to the later axis), in x, y, z order, projected onto
/// the plane.
void ResolveQuadAxes(const std::optional<Value>& uValue, ShapeDesc* s) {
    const Vec3& n = s->normal;
    if (uValue) {
        Vec3 u = uValue->Vector3();
        Vec3 inPlane = u - Dot(u, n) * n;
        if (!(Length(inPlane) > 1e-4f * Length(u)))
            uValue->Fail("u must not be parallel to the normal");
        s->u = u;
        s->axisU = Normalize(inPlane);
        s->axisV = Normalize(Cross(n, s->axisU));
        return;
    }
    static const Vec3 kAxes[3] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    int dominant = MaxDimension(Abs(n));
    const Vec3& a = kAxes[dominant == 0 ? 1 : 0];
    const Vec3& b = kAxes[dominant == 2 ? 1 : 2];
    s->axisU = Normalize(a - Dot(a, n) * n);
    s->axisV = Normalize(b - Dot(b, n) * n - Dot(b, s->axisU) * s->axisU);
}

void ParseGeometry(Object& o, const std::string& directory, ShapeDesc* s) {
    if (s->type == "obj") {
        Value file = o.Require("file");
        if (file.String().empty()) file.Fail("must not be empty");
        s->file = ResolvePath(file.String(), directory);
        s->fileLoc = file.Loc();
    } else if (s->type == "quad") {
        s->center = o.Vector3("center", s->center);
        if (std::optional<Value> normal = o.Find("normal"))
            s->normal = UnitVector(*normal);
        if (std::optional<Value> size = o.Find("size"))
            s->size = size->Vector2(Range::Above(0));
        ResolveQuadAxes(o.Find("u"), s);
    } else if (s->type == "box") {
        s->min = o.Vector3("min", s->min);
        s->max = o.Vector3("max", s->max);
        for (int i = 0; i < 3; ++i) {
            if (!(s->max[i] > s->min[i]))
                o.Find("max").value_or(o.Self()).Fail(
                    "must be greater than 'min' on every axis (the box is empty or "
                    "flat)");
        }
    } else {
        s->center = o.Vector3("center", s->center);
        s->radius = float(o.Number("radius", s->radius, Range::Above(0)));
    }
}

ShapeDesc ParseShape(const Value& value,
                     const std::map<std::string, MaterialDesc>& materials,
                     const std::string& directory) {
    Object o(value);
    ShapeDesc s;
    s.loc = value.Loc();
    s.type = o.Require("type").Choice({"obj", "quad", "box", "sphere"}, "shape type");
    ParseGeometry(o, directory, &s);
    ParseMaterialRef(o, materials, &s);
    s.emission = o.Colour("emission", s.emission, EmissionRange());
    s.twoSided = o.Bool("two_sided", s.twoSided);
    // A quad faces its `normal`; meshes keep their file's winding.
    if (s.type == "box" || s.type == "sphere")
        s.flipNormals = o.Bool("flip_normals", s.flipNormals);
    if (std::optional<Value> transform = o.Find("transform"))
        s.transform = ParseTransform(*transform);
    o.RejectUnknownKeys();
    return s;
}

}  // namespace

std::vector<ShapeDesc> ParseShapes(const Value& value,
                                   const std::map<std::string, MaterialDesc>& materials,
                                   const std::string& directory) {
    std::vector<ShapeDesc> shapes;
    for (const Value& element : value.Elements())
        shapes.push_back(ParseShape(element, materials, directory));
    return shapes;
}

}  // namespace mlt::json
