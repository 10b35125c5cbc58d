// GroupMoments (scene/group_moments.h): the variance of a weighted mean of independent
// group estimates, against hand-computed values.
#include "mlt/scene/group_moments.h"

#include <gtest/gtest.h>

namespace mlt {
namespace {

TEST(GroupMoments, EqualWeightsGiveTheSampleVarianceOverTheGroups) {
    GroupMoments m;
    for (double x : {1.0, 2.0, 3.0, 4.0}) m.Add(x, 2 * x, 0, 1);
    EXPECT_EQ(m.groups, 4u);
    EXPECT_DOUBLE_EQ(m.mean[0], 2.5);
    // Sample variance 5/3 over 4 groups; the second channel is twice the first.
    EXPECT_FLOAT_EQ(m.VarianceOfMean().r, float(5.0 / 3 / 4));
    EXPECT_FLOAT_EQ(m.VarianceOfMean().g, float(4 * 5.0 / 3 / 4));
    EXPECT_EQ(m.VarianceOfMean().b, 0.0f);
}

TEST(GroupMoments, WeightsCountAsSamples) {
    // x = 1 of weight 1 and x = 3 of weight 3: mean 2.5, m2 = 2.25 + 0.75 = 3, and
    // Var = m2 / ((G - 1) W) = 3 / 4.
    GroupMoments m;
    m.Add(1, 1, 1, 1);
    m.Add(3, 3, 3, 3);
    m.Add(100, 100, 100, 0);  // no weight: ignored
    EXPECT_EQ(m.groups, 2u);
    EXPECT_DOUBLE_EQ(m.weight, 4);
    EXPECT_DOUBLE_EQ(m.mean[1], 2.5);
    EXPECT_FLOAT_EQ(m.VarianceOfMean().r, 0.75f);
}

TEST(GroupMoments, EqualGroupsHaveNoVariance) {
    GroupMoments m;
    for (int k = 0; k < 8; ++k) m.Add(17, 17, 17, 2);
    EXPECT_EQ(m.VarianceOfMean().r, 0.0f);
}

}  // namespace
}  // namespace mlt
