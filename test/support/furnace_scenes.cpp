#include "support/furnace_scenes.h"

#include "support/mlt_scenes.h"

namespace mlt::test {

std::string SlabScene(const SlabSetup& s) {
    const char* kTemplate = R"({
  "camera": { "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 8 },
  "film": { "width": {SIZE}, "height": {SIZE} },
  "render": { "integrator": "{INTEGRATOR}", "spp": {SPP}, "seed": 11{EXTRA} },
  "materials": { "black": { "type": "lambert", "albedo": 0 } },
  "shapes": [ { "type": "quad", "center": [0, 0, -1], "normal": [0, 0, 1], "size": [20, 20],
                "material": "black"{EMISSION} } ],
  "media": [ { "type": "homogeneous", "sigma_a": {SIGMA}, "emission": {LE},
               "bounds": { "min": [-5, -5, 1], "max": [5, 5, 2] } } ]
})";
    std::string json = Fill(kTemplate, "SIZE", std::to_string(s.size));
    json = Fill(json, "INTEGRATOR", s.integrator);
    json = Fill(json, "SPP", std::to_string(s.spp));
    json = Fill(json, "EXTRA", s.renderExtra);
    json = Fill(json, "EMISSION", s.behind > 0 ? ", \"emission\": " + std::to_string(s.behind) : "");
    json = Fill(json, "SIGMA", std::to_string(s.sigmaA));
    return Fill(json, "LE", std::to_string(s.Le));
}

std::string BoxFurnaceScene(const std::string& integrator, int size, int spp,
                            const std::string& medium, const std::string& method) {
    const char* kTemplate = R"({
  "camera": { "eye": [0.1, 0.2, -0.1], "look_at": [1, 0.3, 0.5], "up": [0, 1, 0], "fov": 70 },
  "film": { "width": {SIZE}, "height": {SIZE} },
  "render": { "integrator": "{INTEGRATOR}", "spp": {SPP}, "max_depth": 1000000, "seed": 3,
              "marcher": { "method": "{METHOD}", "step": 0.5 } },
  "materials": { "black": { "type": "lambert", "albedo": 0 } },
  "shapes": [ { "type": "box", "min": [-1, -1, -1], "max": [1, 1, 1], "flip_normals": true,
                "material": "black", "emission": 0.75 } ],
  "media": [ {MEDIUM} ]
})";
    std::string json = Fill(kTemplate, "INTEGRATOR", integrator);
    json = Fill(json, "SIZE", std::to_string(size));
    json = Fill(json, "SPP", std::to_string(spp));
    json = Fill(json, "METHOD", method);
    return Fill(json, "MEDIUM", medium);
}

}  // namespace mlt::test
