// Blackbody colours: Planck x CIE 1931 (Wyman, Sloan and Shirley 2013), Rec.709.

#include "mlt/core/blackbody.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mlt {
namespace {

/// Second radiation constant hc/k in nm K (CODATA 2018: 1.438776877e-2 m K).
constexpr double kC2 = 1.438776877e7;
constexpr int kFirstNm = 360, kLastNm = 830;

/// The fit's piecewise Gaussian: widths s1 below the mean, s2 above.
double Lobe(double x, double mean, double s1, double s2) {
    const double t = (x - mean) / (x < mean ? s1 : s2);
    return std::exp(-0.5 * t * t);
}

/// The CMFs at kFirstNm, kFirstNm + 1, ... kLastNm.
const std::vector<XYZ>& Cmf() {
    static const std::vector<XYZ> cmf = [] {
        std::vector<XYZ> v;
        for (int nm = kFirstNm; nm <= kLastNm; ++nm) v.push_back(CieCmfWyman(nm));
        return v;
    }();
    return cmf;
}

/// Colours of luminance 1 in 1 K steps from 0 to kBlackbodyMaxKelvin, those below
/// kBlackbodyMinColourKelvin being the colour there.
struct Table {
    std::vector<RGB> colour;
    Table() {
        colour.resize(size_t(kBlackbodyMaxKelvin) + 1);
        const size_t first = size_t(kBlackbodyMinColourKelvin);
        for (size_t k = first; k < colour.size(); ++k) {
            const RGB c = Rec709FromXYZ(BlackbodyXYZ(double(k)));
            colour[k] = c / c.Luminance();
        }
        for (size_t k = 0; k < first; ++k) colour[k] = colour[first];
    }
};

const Table& TheTable() {
    static const Table table;
    return table;
}

}  // namespace

XYZ CieCmfWyman(double nm) {
    // Wyman, Sloan and Shirley 2013, section 2.2 (the multi-lobe fit).
    XYZ c;
    c.x = 1.056 * Lobe(nm, 599.8, 37.9, 31.0) + 0.362 * Lobe(nm, 442.0, 16.0, 26.7) -
          0.065 * Lobe(nm, 501.1, 20.4, 26.2);
    c.y = 0.821 * Lobe(nm, 568.8, 46.9, 40.5) + 0.286 * Lobe(nm, 530.9, 16.3, 31.1);
    c.z = 1.217 * Lobe(nm, 437.0, 11.8, 36.0) + 0.681 * Lobe(nm, 459.0, 26.0, 13.8);
    return c;
}

XYZ BlackbodyXYZ(double kelvin) {
    // B(nm) / B(830 nm), which neither underflows nor overflows at any kelvin > 0:
    // (830/nm)^5 exp(x830 - x) (1 - exp(-x830)) / (1 - exp(-x)), x = c2 / (nm T).
    const std::vector<XYZ>& cmf = Cmf();
    XYZ sum;
    const double xLast = kC2 / (kLastNm * kelvin);
    for (int i = 0; i < int(cmf.size()); ++i) {
        const double nm = kFirstNm + i;
        const double x = kC2 / (nm * kelvin);
        const double b = std::pow(kLastNm / nm, 5) * std::exp(xLast - x) *
                         (-std::expm1(-xLast)) / (-std::expm1(-x));
        sum.x += b * cmf[i].x;
        sum.y += b * cmf[i].y;
        sum.z += b * cmf[i].z;
    }
    return sum;
}

RGB Rec709FromXYZ(const XYZ& c) {
    return RGB(float(3.2404542 * c.x - 1.5371385 * c.y - 0.4985314 * c.z),
               float(-0.9692660 * c.x + 1.8760108 * c.y + 0.0415560 * c.z),
               float(0.0556434 * c.x - 0.2040259 * c.y + 1.0572252 * c.z));
}

XYZ XYZFromRec709(const RGB& c) {
    return {0.4124564 * c.r + 0.3575761 * c.g + 0.1804375 * c.b,
            0.2126729 * c.r + 0.7151522 * c.g + 0.0721750 * c.b,
            0.0193339 * c.r + 0.1191920 * c.g + 0.9503041 * c.b};
}

RGB BlackbodyColour(float kelvin) {
    const std::vector<RGB>& t = TheTable().colour;
    if (!(kelvin > 0)) return t[0];
    if (kelvin >= kBlackbodyMaxKelvin) return t.back();
    const int i = int(kelvin);
    const float f = kelvin - float(i);
    return t[i] * (1 - f) + t[i + 1] * f;
}

RGB BlackbodyRadiance(float kelvin) {
    if (!(kelvin > 0)) return RGB(0);
    const RGB c = BlackbodyColour(kelvin);
    const float r = kelvin / kBlackbodyReferenceKelvin;
    return RGB(std::max(c.r, 0.0f), std::max(c.g, 0.0f), std::max(c.b, 0.0f)) *
           (r * r * r * r);
}

}  // namespace mlt
