// The `lights` section: point, spot, sun and environment lights. (Area lights are shapes
// with an `emission`.)

#include <algorithm>

#include "json_scene.h"

namespace mlt::json {
namespace {

const Range kNonNegative = Range::AtLeast(0);

void ParseSpot(Object& o, LightDesc* l) {
    l->position = o.Vector3("position", l->position);
    if (std::optional<Value> d = o.Find("direction")) l->direction = UnitVector(*d);
    l->intensity = o.Colour("intensity", l->intensity, EmissionRange());
    l->coneAngle = float(o.Number("cone_angle", l->coneAngle, Range::Open(0, 180)));
    std::optional<Value> falloff = o.Find("falloff_angle");
    // Without an explicit falloff_angle, the default is clipped to the cone.
    if (!falloff) l->falloffAngle = std::min(l->falloffAngle, l->coneAngle);
    if (falloff) l->falloffAngle = float(falloff->Number(Range::Closed(0, l->coneAngle)));
}

}  // namespace

std::vector<LightDesc> ParseLights(const Value& value) {
    std::vector<LightDesc> lights;
    for (const Value& element : value.Elements()) {
        Object o(element);
        LightDesc l;
        l.loc = element.Loc();
        Value type = o.Require("type");
        if (type.Raw() == "area")
            type.Fail(
                "there is no 'area' light type: give a shape an 'emission' instead");
        l.type = type.Choice({"point", "spot", "sun", "environment"}, "light type");
        if (l.type == "point") {
            l.position = o.Vector3("position", l.position);
            l.intensity = o.Colour("intensity", l.intensity, EmissionRange());
        } else if (l.type == "spot") {
            ParseSpot(o, &l);
        } else if (l.type == "sun") {
            if (std::optional<Value> d = o.Find("direction"))
                l.direction = UnitVector(*d);
            l.irradiance = o.Colour("irradiance", l.irradiance, EmissionRange());
            l.angularRadius =
                float(o.Number("angular_radius", l.angularRadius, Range::Closed(0, 90)));
        } else {
            l.radiance = o.Colour("radiance", l.radiance, EmissionRange());
        }
        o.RejectUnknownKeys();
        lights.push_back(l);
    }
    return lights;
}

}  // namespace mlt::json
