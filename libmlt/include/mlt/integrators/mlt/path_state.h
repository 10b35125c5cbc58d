#pragma once
/// The state of a Metropolis chain: one full path x_0 (on a light) ... x_k (the eye)
/// in path space (docs/algorithm.md, 2), with the transmittance of each edge in the
/// cell model of the media (media/cell_media.h), its contribution f(x)
/// (RGB, from path/measurement.h), the scalar f the chain targets (luminance) and its
/// image point; and what every mutation needs around it: the context of a render, and
/// the densities of sampling each vertex from either side (path/vertex.h).

#include <cstdint>
#include <ostream>
#include <vector>

#include "mlt/core/rng.h"
#include "mlt/media/cell_media.h"
#include "mlt/path/media_segment.h"
#include "mlt/path/mis.h"
#include "mlt/path/propagation.h"
#include "mlt/path/subpath.h"
#include "mlt/path/vertex.h"

namespace mlt {

/// Settings of a Metropolis render that the mutations read.
struct MltSettings {
    int maxVertices = 66;  ///< max_depth + 2: light, scattering events, eye
    float dmin = 0.1f;     ///< smallest perturbation, pixels
    float dmax = 30.0f;    ///< largest perturbation, pixels
    /// Bootstrap sample i starts in pixel i mod pixels (the sample count is then a
    /// multiple of the pixel count); otherwise anywhere in the image.
    bool stratifyBootstrap = false;
};

/// What the sampling routines of a render share. Immutable; thread-safe to read.
struct MltContext {
    const Scene& scene;
    const CellMedia& media;
    MltSettings settings;
    CellPropagation propagation{media};  ///< the walks' model (path/propagation.h)
    /// The bootstrap's equiangular sampling in next-event estimation, as bdpt's
    /// (path/connect.h: ConnectEquiangular).
    EquiangularTargets equiangular{scene, &media};
    /// The angle one pixel subtends at the image centre (radians): the unit in which
    /// the light perturbation measures its angles.
    float PixelAngle() const;
};

/// The random stream and ray counter of one chain (or bootstrap sample).
struct Sampler {
    const MltContext& ctx;
    Rng& rng;
    uint64_t& rays;
};
/// The same as the context of path/subpath.h's walks, in the cell model.
inline WalkContext Walker(const Sampler& s) {
    return {s.ctx.scene, s.ctx.propagation, s.rng, s.rays};
}

struct MltPath {
    std::vector<Vertex> v;  ///< v[0] emits, v.back() is the eye
    std::vector<RGB> T;     ///< T[i]: edge v[i] - v[i+1]; zero when occluded
    /// f(x) / luminance: the colour of f (radiance sense, We included) with luminance
    /// one, what a step splats per unit of weight.
    RGB color;
    /// The scalar f (luminance of f) the chain's target is proportional to; double: long
    /// paths can have an f beyond the float range.
    double luminance = 0;
    Vec2 pRaster;  ///< image point (raster coordinates)

    /// f(x) in RGB (may overflow the float range on very long paths; for tests).
    RGB F() const { return color * float(luminance); }

    int Vertices() const { return int(v.size()); }
    int Edges() const { return int(v.size()) - 1; }
    const Vertex& Eye() const { return v.back(); }
};

std::ostream& operator<<(std::ostream& os, const MltPath& x);

/// Sets color, luminance and pRaster of a path whose vertices and edge transmittances
/// are set, with f from path/measurement.h's factors multiplied in double (luminance 0
/// when the eye does not see v[k-1], or when f is not finite: `bad`, and the calling
/// thread's NonFiniteContributions(), then count it). Delta vertices need only their
/// flag: their lobe is evaluated in radiance mode from the path (path/measurement.h).
void EvaluatePath(const Scene& scene, MltPath* x, uint64_t* bad = nullptr);
/// How many NaN or infinite contributions EvaluatePath has rejected on this thread (a
/// chain reads it before and after each step: a chain runs on one thread throughout).
uint64_t NonFiniteContributions();

/// The densities pL[i] (x_i sampled from x_i-1, x_i-2: light side) and pE[i] (from
/// x_i+1, x_i+2: eye side) of every vertex, in area or volume measure with propagation,
/// as path/vertex.h states them and the walks of integrators/mlt/walk.h sample them
/// (pL through a refraction times J, in f's measure); delta[i] marks singular vertices.
/// pL of the eye and pE of a delta light are 0.
PathDensities FullPathDensities(const Scene& scene, const MltPath& x);

/// Whether two vertices are the same point of path space: bitwise equal positions and
/// the same kind; at infinity, the same light and direction.
bool SameVertex(const Vertex& a, const Vertex& b);

/// V(a <-> b) times EdgeT (zero when occluded); one ray.
RGB VisibleEdgeT(const Sampler& s, const Vertex& a, const Vertex& b);

/// Whether the surface vertex v scatters by a singular lobe (its BSDF is singular).
bool IsSingularSurface(const Vertex& v);

/// A uniform double in [0, 1) from two 32-bit draws (for choices over long lists).
double UniformDouble(Rng& rng);

}  // namespace mlt
