// The `materials` section: an object from material name to {type, parameters}.

#include "json_scene.h"

namespace mlt::json {
namespace {

/// Reflectances: a surface cannot reflect more than it receives.
const Range kReflectance = Range::Closed(0, 1);

void ParseWard(Object& o, MaterialDesc* m) {
    m->diffuse = o.Colour("diffuse", m->diffuse, kReflectance);
    m->specular = o.Colour("specular", m->specular, kReflectance);
    m->roughness = float(o.Number("roughness", m->roughness, Range::OpenClosed(0, 1)));
    for (int c = 0; c < 3; ++c) {
        if (m->diffuse[c] + m->specular[c] > 1.0f + 1e-6f) {
            o.Find("specular")
                .value_or(o.Self())
                .Fail(
                    "diffuse + specular must not exceed 1 in any channel (energy "
                    "conservation), got " +
                    FormatNumber(m->diffuse[c] + m->specular[c]));
        }
    }
}

MaterialDesc ParseMaterial(const std::string& name, const Value& value) {
    Object o(value);
    MaterialDesc m;
    m.loc = value.Loc();
    m.name = name;
    m.type = o.Require("type").Choice({"lambert", "ward", "mirror", "dielectric"},
                                      "material type");
    if (m.type == "lambert") {
        m.albedo = o.Colour("albedo", m.albedo, kReflectance);
    } else if (m.type == "ward") {
        ParseWard(o, &m);
    } else if (m.type == "mirror") {
        m.reflectance = o.Colour("reflectance", m.reflectance, kReflectance);
    } else {
        m.ior = float(o.Number("ior", m.ior, Range::Above(0)));
        m.reflectance = o.Colour("reflectance", m.reflectance, kReflectance);
    }
    o.RejectUnknownKeys();
    return m;
}

}  // namespace

std::map<std::string, MaterialDesc> ParseMaterials(const Value& value) {
    Object o(value);
    std::map<std::string, MaterialDesc> materials;
    for (const std::string& name : o.Keys()) {
        Value material = *o.Find(name);
        if (name.empty()) material.Fail("a material name must not be empty");
        materials.emplace(name, ParseMaterial(name, material));
    }
    return materials;
}

}  // namespace mlt::json
