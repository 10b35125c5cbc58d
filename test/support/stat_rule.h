#pragma once
/// The one rule for every statistical assertion of the suite: its false-alarm rate.
///
/// A statistical test case (one ctest entry) fails a correct renderer with probability
/// at most kCaseFalseAlarm, whatever the machine: Embree and libm pick instruction paths
/// from the CPU, so another machine draws other samples from the same seeds, and "passes
/// here" says nothing. The suite holds fewer than kMaxStatCases such cases, so a CI run
/// fails by chance with probability below kSuiteFalseAlarm (scripts/stat-sweep.sh counts
/// the cases and measures the observed rate over many seeds).
///
/// A case that makes m comparisons gives each the level SidakLevel(kCaseFalseAlarm, m)
/// and compares its statistic with the critical value of its distribution: Student's t
/// at the comparison's degrees of freedom (Welch-Satterthwaite for two samples), the
/// normal when the standard error is known, chi-square through support/chi2.h.
///
/// Seeds: a case's seeds are Seed(base, ...) so that MLT_TEST_SEED=K (K > 0) reruns the
/// whole suite on fresh, independent streams; unset or 0 keeps the committed seeds.

#include <cstdint>
#include <string>
#include <vector>

#include "mlt/core/statistics.h"

namespace mlt::test {

/// The suite's chance of one false failure per run, and the cases that share it.
constexpr double kSuiteFalseAlarm = 1e-3;
constexpr int kMaxStatCases = 500;
/// Each statistical case's family-wise false-alarm rate.
constexpr double kCaseFalseAlarm = kSuiteFalseAlarm / kMaxStatCases;

/// Sidak's per-comparison level and the normal's two-sided tail and critical value:
/// the library's own (mlt/core/statistics.h), which mlt-imgtool check uses too.
using ::mlt::NormalTwoSidedCritical;
using ::mlt::NormalTwoSidedP;
using ::mlt::SidakLevel;
/// P(|T| > t) for Student's t with `dof` > 0 degrees of freedom (real-valued, as
/// Welch's), and the two-sided critical value at level alpha.
double StudentTwoSidedP(double t, double dof);
double StudentTwoSidedCritical(double alpha, double dof);

/// Mean, standard error and count of independent values (e.g. per-run image means).
struct SampleMean {
    double mean = 0, stdErr = 0;
    int n = 0;
    double Dof() const { return n - 1; }
};
SampleMean MeanOf(const std::vector<double>& values);

/// Welch's two-sample t statistic and its Welch-Satterthwaite degrees of freedom.
struct TStat {
    double t = 0, dof = 1;
};
TStat Welch(const SampleMean& a, const SampleMean& b);
/// One sample against a known value (t at n - 1 degrees of freedom).
TStat Against(const SampleMean& a, double expected);

/// The comparisons of one test case: each Check counts against the family's Sidak
/// level, and a failure message names the comparison, its statistic, the critical
/// value and the case's rate. Use with EXPECT_TRUE(family.Check(...)) << context.
class Family {
public:
    /// `comparisons` is the number of Check calls the case makes (the Sidak size);
    /// `alpha` the case's rate.
    explicit Family(int comparisons, double alpha = kCaseFalseAlarm);
    double Level() const { return level_; }
    double Critical(double dof) const;
    /// |t| within the critical value at its degrees of freedom; records the worst.
    bool Check(const TStat& s);
    /// |z| within the normal critical value (a known standard error).
    bool CheckNormal(double z);
    /// The worst statistic so far in units of its critical value (1 = at the bound).
    double WorstRatio() const { return worst_; }
    std::string Describe(const TStat& s) const;

private:
    double alpha_, level_;
    double worst_ = 0;
};

/// Appends "<suite>.<test> <p>" to the file named by MLT_STAT_PVALUES (nothing when
/// unset): every comparison's p-value, so that scripts/stat-sweep.sh can check that they
/// are uniform under correct code (the calibration of the critical values, not only of
/// their extreme tail). Family::Check calls it; other statistics (chi-square) may too.
void RecordPValue(double p);

/// The seed offset of this run (MLT_TEST_SEED, 0 when unset).
uint64_t SeedOffset();
/// A case's seed: `base` when the offset is 0, else a hash of (base, offset).
uint64_t Seed(uint64_t base);

}  // namespace mlt::test
