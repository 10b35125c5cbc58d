#pragma once
/// The light of emitting media for Metropolis light transport: the paths whose light
/// end x_0 is a point of an emitting medium (fire, explosions: a VDB emission grid, or
/// a homogeneous medium's `emission`).
///
/// MLT splits the measurement contribution in two parts that do not overlap:
/// - paths that start on a surface emitter or an infinite light: the Markov chains'
///   target (path/measurement.h's f has no medium emission: EmissionFactor is zero at
///   a medium vertex, and the bootstrap's strategies end on lights only), plus the
///   one-edge paths of RenderDirect (direct.h);
/// - paths that start at an emitting medium point: estimated here, outside the chains,
///   by the estimator bdpt uses for them (integrators/bdpt.cpp: SamplePixel), i.e.
///   camera subpaths (path/subpath.h: CameraSubpath, with the scene's own marcher,
///   path/propagation.h: MarcherPropagation) adding beta * Le at each of their medium
///   vertices. The image is added to the chains' one.
///
/// Samples per pixel: as RenderDirect's (DirectSpp), stratified over the pixel; none at
/// all (zero cost) when no medium of the scene emits. The samples run in the one pixel
/// loop (pixel_loop.h, streams from HashSeed(seed, tag)), so the image is bit-identical
/// for any thread count.

#include <cstdint>

#include "mlt/core/image.h"
#include "mlt/integrators/stop.h"
#include "mlt/parallel/parallel.h"
#include "mlt/scene/scene.h"

namespace mlt {

/// The camera subpaths per pixel a render of `scene` asks for: 0 when no medium of the
/// scene emits, else DirectSpp (direct.h).
int MediumEmissionSpp(const Scene& scene);

struct MediumEmission {
    Image image;           ///< width x height; empty (0 x 0) when nothing was rendered
    int spp = 0;           ///< samples per pixel asked for (0 = skipped)
    uint64_t samples = 0;  ///< camera subpaths traced, over all pixels
    uint64_t rays = 0;
    uint64_t bad = 0;          ///< NaN, infinite or negative samples, left out
    bool interrupted = false;  ///< `stop` cut it short (pixels keep their own counts)
    double seconds = 0;        ///< wall time

    /// "mlt/medium_emission_spp": the mean samples per pixel taken (0 when skipped), and
    /// "mlt/medium_emission_seconds".
    void AddMetadata(Image* img) const;
};

/// Renders the emission of the scene's media with `spp` camera subpaths per pixel
/// (MediumEmissionSpp; nothing when 0). The first two samples of every pixel are always
/// taken, so that every pixel is an unbiased estimate with a variance; after them `stop`
/// ends the render
/// between pixels, and each pixel is the mean of the samples it got (each uniform over
/// its pixel whatever the stop).
MediumEmission RenderMediumEmission(const Scene& scene, uint64_t seed, int spp,
                                    ThreadPool& pool, const Stop& stop);

}  // namespace mlt
