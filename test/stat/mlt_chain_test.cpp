// The Markov chain of Metropolis light transport (integrators/mlt/chain.h):
// - replaying a chain's random numbers from a saved state (path and Rng) reproduces the
//   same sequence of path values;
// - expected-value splatting deposits a total luminance of one per step, so the film
//   sums to the number of steps (the integrator's scale b / steps relies on it);
// - mutation choice follows the weights, among the mutations that apply to the path
//   (binomial counts of 40000 draws, normal limit). False-alarm rate: 2e-6 per test
//   (Sidak over 1 comparison, and over the 8 types x paths of the second test).
#include <gtest/gtest.h>

#include <vector>

#include "mlt/integrators/mlt/chain.h"
#include "mlt/integrators/mlt/light_perturbation.h"
#include "mlt/integrators/mlt/propagation_perturbation.h"
#include "mlt/integrators/mlt/sensor_perturbation.h"
#include "support/mlt_scenes.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

MutationWeights AllAvailable() { return {1, 1, 1, 1}; }

TEST(MltChain, ReplayFromASavedStateReproducesThePathValues) {
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 32, 24, ""));
    MutationSet mutations(AllAvailable());
    std::vector<MltPath> starts = test::BootstrapPaths(*fx.ctx, 5, test::Seed(2));
    ASSERT_FALSE(starts.empty());
    Chain chain(*fx.ctx, mutations, starts.back(), Rng(HashSeed(4, 5)));
    for (int i = 0; i < 300; ++i) chain.Step(nullptr);
    const MltPath saved = chain.Current();
    const Rng savedRng = chain.Random();
    std::vector<double> first, second;
    for (int i = 0; i < 500; ++i) {
        chain.Step(nullptr);
        first.push_back(chain.Current().luminance);
    }
    Chain replay(*fx.ctx, mutations, saved, savedRng);
    for (int i = 0; i < 500; ++i) {
        replay.Step(nullptr);
        second.push_back(replay.Current().luminance);
    }
    EXPECT_EQ(first, second);
    EXPECT_EQ(chain.Current().luminance, replay.Current().luminance);
    EXPECT_EQ(chain.Current().color, replay.Current().color);
    EXPECT_TRUE(SamePath(chain.Current(), replay.Current()));
    EXPECT_GT(chain.Stats().byType[0].accepted, 0u);
}

TEST(MltChain, SplatsSumToTheNumberOfSteps) {
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 32, 24, ""));
    MutationSet mutations(AllAvailable());
    std::vector<MltPath> starts = test::BootstrapPaths(*fx.ctx, 3, test::Seed(8));
    ASSERT_FALSE(starts.empty());
    Chain chain(*fx.ctx, mutations, starts[0], Rng(HashSeed(9)));
    SplatBuffer splats(32, 24);
    const int steps = 4000;
    for (int i = 0; i < steps; ++i) chain.Step(&splats);
    EXPECT_TRUE(splats.Dense());  // 8000 splats outgrow a list for 768 pixels
    std::vector<double> sums(3 * 32 * 24, 0.0);
    splats.AddTo(sums.data());
    double sum = 0;
    for (size_t i = 0; i < sums.size(); i += 3)
        sum += RGB(float(sums[i]), float(sums[i + 1]), float(sums[i + 2])).Luminance();
    EXPECT_NEAR(sum, steps, 1e-3 * steps);
    EXPECT_EQ(chain.Stats().mutations, uint64_t(steps));
    EXPECT_EQ(chain.Stats().bad, 0u);
}

TEST(MltChain, MutationsAreChosenByWeight) {
    MutationSet set({3, 1, 0, 0});
    EXPECT_DOUBLE_EQ(set.Probability(MutationType::Bidirectional), 0.75);
    EXPECT_DOUBLE_EQ(set.Probability(MutationType::Light), 0);
    int counts[kMutationTypes] = {};
    Rng rng(test::Seed(1));
    for (int i = 0; i < 40000; ++i) ++counts[int(set.Choose(rng.Uniform()).Type())];
    test::Family family(1);
    const double z = (counts[0] / 40000.0 - 0.75) / std::sqrt(0.75 * 0.25 / 40000);
    EXPECT_TRUE(family.CheckNormal(z)) << family.Describe({z, HUGE_VAL});
    EXPECT_EQ(counts[2] + counts[3], 0);
}

// On a path whose eye-side vertex is on a surface the propagation perturbation does not
// apply: the others share its weight. On one with a medium vertex there it does.
TEST(MltChain, MutationsAreChosenAmongThoseThatApply) {
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 32, 24, ""));
    MutationSet set({2, 1, 1, 4});
    std::vector<MltPath> paths = test::BootstrapPaths(*fx.ctx, 64, test::Seed(64));
    const MltPath* surface = nullptr;
    const MltPath* medium = nullptr;
    for (const MltPath& x : paths)
        (PropagationPerturbation::Applies(x) ? medium : surface) = &x;
    ASSERT_TRUE(surface && medium);
    test::Family family(2 * kMutationTypes);
    for (const MltPath* x : {surface, medium}) {
        const int n = 40000;
        int counts[kMutationTypes] = {};
        Rng rng(test::Seed(11));
        for (int i = 0; i < n; ++i) {
            const Mutation* m = set.Choose(rng.Uniform(), *x);
            ASSERT_NE(m, nullptr);
            ++counts[int(m->Type())];
        }
        double total = 0;
        for (int t = 0; t < kMutationTypes; ++t) {
            const double p = set.Probability(MutationType(t), *x);
            total += p;
            const char* what = x == surface ? " surface path" : " medium path";
            if (p == 0 || p == 1) {
                EXPECT_EQ(counts[t], p * n) << "type " << t << what;
                continue;
            }
            const double z = (counts[t] / double(n) - p) / std::sqrt(p * (1 - p) / n);
            EXPECT_TRUE(family.CheckNormal(z))
                << "type " << t << what << ": " << family.Describe({z, HUGE_VAL});
        }
        EXPECT_NEAR(total, 1, 1e-12);
    }
    EXPECT_EQ(set.Probability(MutationType::Propagation, *surface), 0);
    const double others = 2 +
                          (SensorPerturbation::ReconnectionVertex(*medium) >= 0 ? 1 : 0) +
                          (LightPerturbation::PerturbedVertex(*medium) >= 0 ? 1 : 0);
    EXPECT_NEAR(set.Probability(MutationType::Propagation, *medium), 4 / (others + 4),
                1e-12);
}

}  // namespace
}  // namespace mlt
