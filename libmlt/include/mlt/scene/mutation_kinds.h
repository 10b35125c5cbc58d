#pragma once
/// The table of Metropolis mutations: each kind's name (its weight key in
/// render.mutation_weights, its --mutation-weights position, its statistics' key) and
/// default weight. The enum, the parser, the command line, the metadata and the
/// integrator's factory (integrators/mlt/mutations.cpp) all read this one table, so a
/// new mutation is its class, one row here, one factory line and its test.

#include <array>

namespace mlt {

enum class MutationType { Bidirectional = 0, Sensor, Light, Propagation };

struct MutationKind {
    MutationType type;
    const char* name;      ///< key in render.mutation_weights and in the statistics
    double defaultWeight;  ///< chosen in proportion to the weights; 0 = never
};

/// In MutationType order (the --mutation-weights order).
constexpr std::array<MutationKind, 4> kMutationKinds{{
    {MutationType::Bidirectional, "bidirectional", 1},
    {MutationType::Sensor, "sensor", 1},
    {MutationType::Light, "light", 1},
    {MutationType::Propagation, "propagation", 1},
}};
constexpr int kMutationTypes = int(kMutationKinds.size());

/// One weight per kind, indexed by MutationType.
using MutationWeights = std::array<double, kMutationTypes>;
constexpr MutationWeights DefaultMutationWeights() {
    MutationWeights w{};
    for (int i = 0; i < kMutationTypes; ++i)
        w[size_t(i)] = kMutationKinds[size_t(i)].defaultWeight;
    return w;
}

constexpr const char* ToString(MutationType t) { return kMutationKinds[size_t(t)].name; }

namespace detail {
constexpr bool KindsInEnumOrder() {
    for (int i = 0; i < kMutationTypes; ++i)
        if (int(kMutationKinds[size_t(i)].type) != i) return false;
    return true;
}
}  // namespace detail
static_assert(detail::KindsInEnumOrder(), "kMutationKinds must follow MutationType");

}  // namespace mlt
