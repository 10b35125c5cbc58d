#pragma once
/// Stage 1 of 3 (parse -> build -> render): the plain description of a scene file.
/// Every value has been type- and range-checked by the parser; each entity remembers
/// where it came from (file and JSON path) so the builder can report errors there.
/// No third-party types.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "mlt/core/spectrum.h"
#include "mlt/core/transform.h"
#include "mlt/core/vec.h"
#include "mlt/scene/mutation_kinds.h"

namespace mlt {

/// Where a value came from: the scene file and the JSON pointer of the value.
struct SourceLoc {
    std::string file;  ///< as given on the command line
    std::string path;  ///< JSON pointer, e.g. "/shapes/2/material"
};

struct CameraDesc {
    SourceLoc loc;
    Vec3 eye{0, 1, 4}, lookAt{0, 1, 0}, up{0, 1, 0};
    float fovDegrees = 40;  ///< vertical, in (0, 180)
};

struct FilmDesc {
    SourceLoc loc;
    int width = 352, height = 288;
    float exposure = 0;  ///< stops, for the PNG preview only
};

struct MarcherDesc {
    SourceLoc loc;
    std::string method =
        "random_offset";  ///< equidistant | stratified | random_offset | delta
    float step = 0.5f;    ///< base step, in voxels
    float stepGrowth =
        0;  ///< step grows by this fraction per unit of distance to the camera
};

/// render.frames: frames first, first + step, ... up to last.
struct FrameRange {
    int first = 0, last = 0, step = 1;
};

/// The `render` block; command-line flags override it (see RenderOptions).
struct RenderDesc {
    SourceLoc loc;
    std::string integrator = "pt";
    /// pt, bdpt: independent | sobol, where a sample's numbers come from
    /// (core/sampler.h).
    std::string sampler = "sobol";
    uint64_t seed = 1;
    int spp = 16;
    double mutationsPerPixel = 500;
    int maxDepth = 64;
    double timeLimit = 0;  ///< seconds; 0 = none
    /// Stop once the estimated relative RMSE is at most this (and reliable), at a
    /// whole-image round; 0 = none.
    double targetError = 0;
    /// Whether spp, mutations_per_pixel were given (by the file or a flag): without,
    /// a target error has no sample cap.
    bool sppGiven = false, mutationsGiven = false;
    int threads = 0;  ///< 0 = all hardware threads
    double maxMemoryMB =
        0;  ///< refuse renders estimated to need more; 0 = what is available
    /// mlt: BDPT paths drawn to estimate b and seed the chains; 0 = from the mutations
    /// (MltBootstrapSamples, mlt.h)
    int bootstrapSamples = 0;
    int chains =
        0;  ///< mlt: independent Markov chains; 0 = chosen from the mutation count
    MutationWeights mutationWeights =
        DefaultMutationWeights();  ///< mlt (mutation_kinds.h)
    float dmin = 0.1f;             ///< mlt: smallest perturbation, pixels
    float dmax = 0;  ///< mlt: largest perturbation, pixels; 0 = 5% of width + height
    MarcherDesc marcher;
    std::optional<FrameRange> frames;  ///< a sequence: strings' {frame} placeholders
};

struct MaterialDesc {
    SourceLoc loc;
    std::string name;
    std::string type;        ///< lambert | ward | mirror | dielectric
    RGB albedo{0.8f};        ///< lambert
    RGB diffuse{0.5f};       ///< ward
    RGB specular{0.2f};      ///< ward
    float roughness = 0.1f;  ///< ward alpha, > 0
    RGB reflectance{1.0f};   ///< mirror; dielectric tint of reflection and transmission
    float ior = 1.5f;        ///< dielectric, > 0
};

struct ShapeDesc {
    SourceLoc loc;
    std::string type;       ///< obj | quad | box | sphere
    std::string file;       ///< obj: path resolved against the scene file's folder
    SourceLoc fileLoc;      ///< obj: where `file` was given, for the mesh loader's errors
    Vec3 center{0};         ///< quad, sphere
    Vec3 normal{0, 1, 0};   ///< quad: unit length
    std::optional<Vec3> u;  ///< quad: explicit first in-plane axis, as given
    Vec3 axisU{1, 0, 0}, axisV{0, 0, 1};  ///< quad: resolved unit in-plane axes
    Vec2 size{1, 1};                      ///< quad: full extent along axisU, axisV
    Vec3 min{-1}, max{1};                 ///< box
    float radius = 1;                     ///< sphere
    bool flipNormals = false;             ///< box, sphere: normals point inwards
    std::string material;                 ///< name in `materials`
    SourceLoc materialLoc;
    RGB emission{0};  ///< radiance; black = not a light
    bool twoSided = false;
    Transform transform;  ///< object to world; identity when absent
};

struct LightDesc {
    SourceLoc loc;
    std::string type;  ///< point | spot | sun | environment
    Vec3 position{0};
    Vec3 direction{0, -1, 0};  ///< spot, sun: unit length, the way the light travels
    RGB intensity{1};          ///< point, spot: radiant intensity (W/sr)
    float coneAngle = 30, falloffAngle = 25;  ///< spot, degrees (half-angles)
    RGB irradiance{1};        ///< sun, on a plane perpendicular to `direction`
    float angularRadius = 0;  ///< sun, degrees; 0 = a delta direction
    RGB radiance{1};          ///< environment
};

/// A phase function: isotropic | hg (g) | schlick (k) | schlick_mix (lobes).
struct PhaseDesc {
    SourceLoc loc;
    std::string type = "isotropic";
    float g = 0;  ///< hg
    float k = 0;  ///< schlick (given as k, or as g converted by k = 1.55 g - 0.55 g^3)
    struct Lobe {
        float k, weight;
    };
    std::vector<Lobe> lobes;  ///< schlick_mix, weights normalised to sum 1
};

/// A `homogeneous` medium: coefficients per scene unit.
struct HomogeneousMediumDesc {
    RGB sigma_a{0}, sigma_s{0};
    RGB emission{0};  ///< Le per unit length
};

/// A `vdb` medium: a density grid of a .vdb file (media/vdb_medium.h).
/// One role's grid of a vdb medium: its name (nullopt: found by the role's common
/// names when loading; "": none) and the key that named it, relative to the medium.
struct VdbGridDesc {
    std::optional<std::string> name;
    std::string key;
};

struct VdbMediumDesc {
    std::string file;  ///< resolved against the scene file's folder
    SourceLoc fileLoc;
    VdbGridDesc density{std::nullopt, "/grid"};  ///< `grid` or `grids.density`
    float densityScale = 1;
    /// Multipliers of density_scale * density (derived from `albedo` when that is given).
    RGB sigma_a{0}, sigma_s{1};
    VdbGridDesc flame{std::nullopt, "/grids/flame"};  ///< `emission_grid`, `grids.flame`
    float emissionScale = 1;
    RGB emission{1};  ///< colour of the flame grid
    VdbGridDesc temperature{std::nullopt, "/grids/temperature"};
    float temperatureScale = 1, temperatureOffset = 0;  ///< kelvin = scale * v + offset
    float blackbodyIntensity = 1;
    VdbGridDesc color{std::nullopt, "/grids/color"};  ///< `grids.color`: tints the albedo
    bool levelSetToFog = false;
};

/// One entry of `media`: what every kind has, and the kind's own parameters.
struct MediumDesc {
    SourceLoc loc;
    std::variant<HomogeneousMediumDesc, VdbMediumDesc> kind;
    std::optional<std::pair<Vec3, Vec3>> bounds;  ///< homogeneous: object-space box;
                                                  ///< vdb: world-space clip box
    Transform transform;
    PhaseDesc phase;

    const VdbMediumDesc* Vdb() const { return std::get_if<VdbMediumDesc>(&kind); }
    VdbMediumDesc* Vdb() { return std::get_if<VdbMediumDesc>(&kind); }
};

struct SceneDesc {
    std::string file;          ///< the scene file as given
    std::string directory;     ///< its folder, for relative paths
    std::optional<int> frame;  ///< the frame its placeholders were replaced for
    /// Parsed without a frame: the JSON pointer of the first string holding a frame
    /// placeholder ("" when none does).
    std::string framePlaceholder;
    /// Hash of the document as parsed (overrides applied, placeholders replaced) and
    /// of the renderer's version: 16 hex digits. Equal hashes, equal renders.
    std::string hash;
    /// The same without render.threads and render.time_limit, which do not change what
    /// a sample computes: equal for the shards of one render (docs/farm.md).
    std::string renderHash;
    /// Hash of the shapes alone (their JSON, and each OBJ file's path, size and time of
    /// change): scenes with equal ones share their ray caster (Scene::Build).
    std::string surfaceHash;
    CameraDesc camera;
    FilmDesc film;
    RenderDesc render;
    std::map<std::string, MaterialDesc> materials;
    std::vector<ShapeDesc> shapes;
    std::vector<LightDesc> lights;
    std::vector<MediumDesc> media;
};

}  // namespace mlt
