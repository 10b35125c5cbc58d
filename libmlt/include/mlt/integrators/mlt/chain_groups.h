#pragma once
/// The replicas behind mlt's variance layer (docs/accuracy.md, docs/mlt.md). Metropolis
/// samples are correlated along a chain, so the spread of single splats says nothing
/// about the image's error; the chains are independent given the bootstrap, so they
/// fall into G groups (chain c in group c mod G, G = min(8, chains)), each with its own
/// splat sums and mutation count M_g beside the one film. Group g's image
/// pixels * b / M_g * (its splats) is an independent estimate of the chains' image
/// C = pixels * b / M * (all splats) = sum_g (M_g / M) C_g, with variance about
/// inversely proportional to M_g: GroupMoments gives Var(C | b). b, common to all
/// groups, adds Var(b) / b^2 * C^2 (first order in the relative error of b).
///
/// The groups are also the chains' image: it is resolved from their sums added in
/// group order, so that shards (docs/farm.md: shard I runs the chains of the groups g
/// with g mod N = I) merge to the one-process image bit for bit.
///
/// Memory: 24 bytes a pixel per group (double sums: long chains add many splats).

#include <cstdint>
#include <string>
#include <vector>

#include "mlt/core/image.h"
#include "mlt/integrators/error_figure.h"
#include "mlt/integrators/mlt/splat_buffer.h"

namespace mlt {

class ChainGroups {
public:
    static constexpr int kMaxGroups = 8;
    ChainGroups(int width, int height, int chains);
    int Groups() const { return groups_; }
    int GroupOf(int chain) const { return chain % groups_; }
    /// A segment's splats and mutations of chain `chain`.
    void Add(int chain, const SplatBuffer& splats, uint64_t mutations);
    /// M, the mutations of all groups.
    uint64_t Mutations() const;
    /// The chains' image pixels * b / M * (the groups' splat sums, added in group
    /// order); black without mutations.
    Image Resolve(double b) const;
    /// The variance of each pixel of the chains' image `chains` (pixels * b / M * film),
    /// given b, plus bVariance / b^2 * chains^2; empty when fewer than two groups ran.
    std::vector<RGB> Variance(const Image& chains, double b, double bVariance) const;
    /// Var(C | b) of each pixel from the groups of `half` (error_figure.h): all of
    /// them, or one half's estimate of the same; empty when fewer than two of them ran
    /// (or, for a half, there are fewer than 8 groups).
    std::vector<RGB> ReplicaVariance(double b, GroupHalf half) const;

    /// Shards: the groups of `other` (same size and count, none of them run here) added.
    void TakeGroups(const ChainGroups& other);
    /// The state as bytes and back (as SampleGroups).
    std::string Save() const;
    static ChainGroups Load(const std::string& bytes, const std::string& file);

private:
    ChainGroups() = default;
    int width_ = 0, height_ = 0, groups_ = 0;
    size_t pixels_ = 0;
    std::vector<double> sums_;         ///< group-major: r, g, b per pixel
    std::vector<uint64_t> mutations_;  ///< M_g
};

}  // namespace mlt
