#pragma once
/// The medium interface. Implementations (listed in media/media.h): HomogeneousMedium
/// (constant coefficients, in the whole scene or a transformed box) and VdbMedium
/// (OpenVDB density grid, trilinear, world space). A medium fills its bounds: surfaces
/// are not medium boundaries (the volume-object model of production renderers).
/// Overlapping media add their coefficients. Immutable and thread-safe.
///
/// Units: sigma_a, sigma_s per scene unit; emission Le is radiance per unit length.

#include <memory>
#include <string>
#include <vector>

#include "mlt/core/aabb.h"
#include "mlt/core/ray.h"
#include "mlt/core/spectrum.h"
#include "mlt/media/phase_function.h"

namespace mlt {

/// Coefficients of one medium at a point.
struct MediumCoefficients {
    RGB sigma_a, sigma_s;
    RGB Le;  ///< emitted radiance per unit length (zero unless the medium emits)
    RGB SigmaT() const { return sigma_a + sigma_s; }
};

/// A ray interval [t0, t1] in which the medium may be non-zero, with an upper bound of
/// sigma_t (largest channel) inside it. Outside every span the medium is exactly zero.
struct MediumSpan {
    float t0 = 0, t1 = 0;
    float majorant = 0;
    bool constant = false;  ///< coefficients are the same everywhere in the span
};

class Medium {
public:
    virtual ~Medium() = default;
    /// World-space box outside which the medium is zero; unbounded homogeneous media
    /// return an infinite box.
    virtual AABB Bounds() const = 0;
    /// Coefficients at the world point `p`. Thread-safe.
    virtual MediumCoefficients At(const Vec3& p) const = 0;
    /// Appends to `spans`, in increasing t and without overlap, the spans of
    /// ray(t) = o + t d with t in [tMin, tMax] where the medium may be non-zero. `d`
    /// need not be unit length; t is the ray's own parameter. Empty space costs next
    /// to nothing (VDB: a DDA over the grid's leaf nodes). Thread-safe.
    virtual void AppendSpans(const Ray& ray, float tMin, float tMax,
                             std::vector<MediumSpan>* spans) const = 0;
    virtual const PhaseFunction& Phase() const = 0;
    /// World length of a voxel (the marcher's step unit); infinity when homogeneous.
    virtual float VoxelSize() const = 0;
    virtual bool IsHomogeneous() const = 0;
    virtual bool Emits() const = 0;
    virtual std::string ToString() const = 0;
};

using MediumPtr = std::shared_ptr<const Medium>;

}  // namespace mlt
