// Blackbody colours against the published Planckian locus (CIE 1931 2-degree).
#include "mlt/core/blackbody.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mlt {
namespace {

struct Xy {
    double x, y;
};

Xy Chromaticity(const XYZ& c) {
    const double s = c.x + c.y + c.z;
    return {c.x / s, c.y / s};
}

// The locus as published (computed with the CIE 1931 tables). Tolerances from the
// Wyman-Sloan-Shirley multi-lobe fit's error: it matches the tables near the lobes'
// peaks, but its x-bar and y-bar tails beyond 700 nm fall to about half of CIE's
// (x-bar(700 nm) 0.0057 against 0.0114), which matters only where Planck's spectrum
// climbs steeply into the deep red: measured off by 0.0107 at 1000 K, 0.0025 at
// 2000 K, below 0.0007 from 4000 K up (printed below). Each tolerance is the
// measured error plus a margin, and 0.003 from 2000 K up, against 0.0055 between
// the 6500 K locus and D65, the smallest distance the test must tell apart.
TEST(Blackbody, TabulatedColoursLieOnThePlanckianLocus) {
    const struct {
        float kelvin;
        Xy xy;
        double tolerance;
    } kLocus[] = {{1000, {0.6528, 0.3444}, 0.012},
                  {2000, {0.5267, 0.4133}, 0.003},
                  {4000, {0.3805, 0.3768}, 0.001},
                  {6500, {0.3135, 0.3236}, 0.001},
                  {10000, {0.2807, 0.2883}, 0.001}};
    for (const auto& p : kLocus) {
        const Xy table = Chromaticity(XYZFromRec709(BlackbodyColour(p.kelvin)));
        const Xy direct = Chromaticity(BlackbodyXYZ(p.kelvin));
        EXPECT_NEAR(table.x, p.xy.x, p.tolerance) << p.kelvin << " K";
        EXPECT_NEAR(table.y, p.xy.y, p.tolerance) << p.kelvin << " K";
        // The table is the integral, through RGB and back.
        EXPECT_NEAR(table.x, direct.x, 1e-5) << p.kelvin << " K";
        EXPECT_NEAR(table.y, direct.y, 1e-5) << p.kelvin << " K";
        std::printf("%6.0f K: x %.4f (locus %.4f), y %.4f (locus %.4f)\n", p.kelvin,
                    table.x, p.xy.x, table.y, p.xy.y);
    }
}

TEST(Blackbody, SixtyFiveHundredKelvinIsNearWhiteInRec709) {
    const RGB c = BlackbodyColour(6500);
    EXPECT_NEAR(c.Luminance(), 1, 1e-5);
    // D65 (0.3127, 0.3290) is RGB(1, 1, 1); the 6500 K locus point lies 0.0055 below.
    const Xy white = Chromaticity(XYZFromRec709(RGB(1)));
    EXPECT_NEAR(white.x, 0.3127, 1e-4);
    EXPECT_NEAR(white.y, 0.3290, 1e-4);
    EXPECT_NEAR(c.r, 1, 0.08) << c;
    EXPECT_NEAR(c.g, 1, 0.08) << c;
    EXPECT_NEAR(c.b, 1, 0.08) << c;
}

TEST(Blackbody, RadianceIsTheClampedColourTimesTFourth) {
    EXPECT_TRUE(BlackbodyRadiance(0).IsBlack());
    EXPECT_TRUE(BlackbodyRadiance(-5).IsBlack());
    EXPECT_TRUE(BlackbodyRadiance(std::nanf("")).IsBlack());
    for (float t : {300.0f, 1000.0f, 1500.5f, 2000.0f, 6500.0f, 19999.5f, 30000.0f}) {
        const RGB c = BlackbodyColour(t), r = BlackbodyRadiance(t);
        const float k4 = std::pow(t / 1000, 4.0f);
        for (int ch = 0; ch < 3; ++ch)
            EXPECT_NEAR(r[ch], std::max(c[ch], 0.0f) * k4, 1e-6f * k4 * 10) << t;
        EXPECT_FALSE(r.HasNegative()) << t;
        EXPECT_TRUE(r.IsFinite()) << t;
    }
    // Luminance 1 at 1000 K before the clamp; hot colours are in gamut.
    EXPECT_NEAR(BlackbodyColour(1000).Luminance(), 1, 1e-5);
    EXPECT_FALSE(BlackbodyColour(3000).HasNegative());
    EXPECT_NEAR(BlackbodyRadiance(2000).Luminance(), 16, 1e-3);
    // Above the table, the colour of 20000 K; below the Draper point, that of 800 K
    // (a red of luminance 1).
    EXPECT_EQ(BlackbodyColour(30000), BlackbodyColour(20000));
    EXPECT_EQ(BlackbodyColour(300), BlackbodyColour(800));
    EXPECT_EQ(BlackbodyColour(0), BlackbodyColour(800));
    EXPECT_GT(BlackbodyColour(800).r, 4);
}

TEST(Blackbody, TableInterpolatesTheIntegral) {
    for (double t : {800.5, 1234.25, 3333.7, 12345.5}) {
        const RGB table = BlackbodyColour(float(t));
        const RGB direct = Rec709FromXYZ(BlackbodyXYZ(t));
        const RGB unit = direct / direct.Luminance();
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(table[ch], unit[ch], 1e-4) << t;
    }
}

}  // namespace
}  // namespace mlt
