// The pace of a checkpointed render's batches of tiles under a time limit (pixel_loop.h
// PacedBatch) and the time left that it reads (Stop::SecondsLeft).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "mlt/integrators/pixel_loop.h"
#include "mlt/integrators/stop.h"

namespace mlt {
namespace {

TEST(PacedBatch, FillsTheTimeLeftWithinItsBounds) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    // No limit, or no batch measured yet: the largest batch.
    EXPECT_EQ(PacedBatch(kInf, 1e-3, 16, 2, 16), 16);
    EXPECT_EQ(PacedBatch(10, 0, 16, 2, 16), 16);
    // 1 ms a tile and sample, 16 samples: 16 ms a tile; 0.1 s left fit 6 tiles.
    EXPECT_EQ(PacedBatch(0.1, 1e-3, 16, 2, 16), 6);
    EXPECT_EQ(PacedBatch(10, 1e-3, 16, 2, 16), 16);    // plenty of time
    EXPECT_EQ(PacedBatch(0.001, 1e-3, 16, 2, 16), 2);  // never below `least`
    EXPECT_EQ(PacedBatch(0, 1e-3, 16, 2, 16), 2);
    // Samples 0 (an empty pass) count as one.
    EXPECT_EQ(PacedBatch(0.005, 1e-3, 0, 1, 16), 5);
}

TEST(Stop, SecondsLeftCountsDownToZero) {
    EXPECT_TRUE(std::isinf(Stop().SecondsLeft()));
    RenderControl control;
    control.timeLimit = 1000;
    const Stop stop(control);
    EXPECT_LE(stop.SecondsLeft(), 1000);
    EXPECT_GT(stop.SecondsLeft(), 900);
    const Stop half = stop.Phase(0.5);  // a phase ends at its share of the limit
    EXPECT_LE(half.SecondsLeft(), 500);
    EXPECT_GT(half.SecondsLeft(), 400);
    control.timeLimit = 1e-6;
    const Stop passed(control);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    EXPECT_EQ(passed.SecondsLeft(), 0);
}

}  // namespace
}  // namespace mlt
