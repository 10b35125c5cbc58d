// The cell model of the media (media/cell_media.h), the deterministic propagation of
// Metropolis light transport, on a VDB blob and a chromatic fog box:
// - transmittance is exactly symmetric, agrees with a march from either end to
//   rounding, and is exact (closed form) for homogeneous media;
// - overlapping media add their optical depths and coefficients;
// - free flights have the density the model states (chi-square over 41 bins at the
//   case's false-alarm rate 2e-6); the other case is an identity, not a test.
#include "mlt/media/cell_media.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/chi2.h"
#include "support/mlt_scenes.h"
#include "support/paths.h"
#include "support/stat_rule.h"

namespace mlt {
namespace {

double RelDiff(double a, double b) {
    double m = std::max(std::abs(a), std::abs(b));
    return m == 0 ? 0 : std::abs(a - b) / m;
}

TEST(CellMedia, TransmittanceIsSymmetricAndExactWhenHomogeneous) {
    std::string dir = test::TempDir("mlt-cells");
    test::MltFixture vdb =
        test::MakeMltFixture(test::Sized(test::VdbBoxScene(dir), 8, 8, ""), dir);
    test::MltFixture fog =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 8, 8, ""));
    Rng rng(test::Seed(3));
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
        Vec3 a(rng.Uniform() * 2 - 1, rng.Uniform() * 2, rng.Uniform() * 2 - 1);
        Vec3 b(rng.Uniform() * 2 - 1, rng.Uniform() * 2, rng.Uniform() * 2 - 1);
        RGB ab = vdb.media->Transmittance(a, b), ba = vdb.media->Transmittance(b, a);
        EXPECT_EQ(ab, ba);  // marched from the same end either way
        // Against marches from a and from b (the same cells, other rounding).
        for (const auto& [o, e] : {std::pair(a, b), std::pair(b, a)}) {
            Vec3 d = e - o;
            RGB tau = vdb.media->OpticalDepth(Ray(o, Normalize(d)), Length(d));
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, RelDiff(std::exp(-tau[c]), ab[c]));
        }
        // The fog fills the box: closed form along the part inside it (all of it here).
        RGB T = fog.media->Transmittance(a, b);
        float d = Distance(a, b);
        RGB sigma_t(0.37f, 0.33f, 0.29f);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(T[c], std::exp(-sigma_t[c] * d), 1e-5f);
    }
    EXPECT_LT(worst, 1e-4);
}

TEST(CellMedia, OverlappingMediaAddTheirDepths) {
    // The blob and the fog box together: along any ray the model's optical depth is
    // the sum of each medium's alone (the cells of one lattice, spans merged once).
    std::string dir = test::TempDir("mlt-cells-two");
    test::MltFixture vdb =
        test::MakeMltFixture(test::Sized(test::VdbBoxScene(dir), 8, 8, ""), dir);
    test::MltFixture fog =
        test::MakeMltFixture(test::Sized(test::FogBoxScene(), 8, 8, ""));
    const MediumPtr grid = vdb.scene->Media().Media()[0];
    const MediumPtr box = fog.scene->Media().Media()[0];
    const float step = vdb.scene->Render().marcher.step;
    const MarchSettings settings = vdb.scene->Media().Settings();
    MediaSet both({box, grid}, settings), gridOnly({grid}, settings),
        boxOnly({box}, settings);
    CellMedia cBoth(both, step), cGrid(gridOnly, step), cBox(boxOnly, step);
    ASSERT_EQ(cBoth.CellSize(), cGrid.CellSize());
    Rng rng(test::Seed(5));
    double worst = 0;
    for (int i = 0; i < 500; ++i) {
        Vec3 a(rng.Uniform() * 3 - 1.5f, rng.Uniform() * 3 - 0.5f,
               rng.Uniform() * 3 - 1.5f);
        Vec3 b(rng.Uniform() * 2 - 1, rng.Uniform() * 2, rng.Uniform() * 2 - 1);
        Ray ray(a, Normalize(b - a));
        const float tMax = 4;
        RGB sum = cGrid.OpticalDepth(ray, tMax) + cBox.OpticalDepth(ray, tMax);
        RGB tau = cBoth.OpticalDepth(ray, tMax);
        for (int c = 0; c < 3; ++c) worst = std::max(worst, RelDiff(tau[c], sum[c]));
        // Coefficients at a point: the grid's from the centre of the point's cell.
        Vec3 p = ray(rng.Uniform() * tMax);
        MediumPoint mp = cBoth.At(p);
        RGB expected = cGrid.At(p).sigma_t + cBox.At(p).sigma_t;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(mp.sigma_t[c], expected[c], 1e-5f);
    }
    EXPECT_LT(worst, 1e-4);
}

TEST(CellMedia, FreeFlightsHaveTheStatedDensity) {
    std::string dir = test::TempDir("mlt-cells-flight");
    test::MltFixture fx =
        test::MakeMltFixture(test::Sized(test::VdbBoxScene(dir), 8, 8, ""), dir);
    // A ray through the blob's centre; distances histogrammed against avg(sigma_t T),
    // with the probability of passing tMax as its own bin.
    Ray ray(Vec3(-0.6f, 1.0f, -0.3f), Normalize(Vec3(1, 0.15f, 0.1f)));
    const float tMax = 1.6f;
    const int bins = 40, n = 400000;
    std::vector<double> observed(bins + 1, 0), expected(bins + 1, 0);
    Rng rng(test::Seed(17));
    for (int i = 0; i < n; ++i) {
        CellFlight ff =
            fx.media->SampleFreeFlight(ray, tMax, rng.Uniform(), rng.Uniform());
        observed[ff.scattered ? std::min(bins - 1, int(ff.t / tMax * bins)) : bins] += 1;
    }
    // Expected: integrate the stated density over each bin (fine midpoint rule).
    const int sub = 400;
    for (int b = 0; b < bins; ++b) {
        for (int j = 0; j < sub; ++j) {
            float t = (b + (j + 0.5f) / sub) * tMax / bins;
            Vec3 p = ray(t);
            RGB T = fx.media->Transmittance(ray.o, p);
            expected[b] +=
                double((fx.media->At(p).sigma_t * T).Average()) * tMax / bins / sub * n;
        }
    }
    expected[bins] = double(fx.media->Transmittance(ray.o, ray(tMax)).Average()) * n;
    test::Chi2Result chi =
        test::Chi2FromCounts(observed, expected, test::kCaseFalseAlarm);
    EXPECT_TRUE(chi.Passed()) << chi.details;
}

}  // namespace
}  // namespace mlt
