#include "mlt/core/transform.h"

#include <cmath>
#include <stdexcept>

namespace mlt {
namespace {

using M4 = std::array<double, 16>;

M4 Identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

M4 Mul(const M4& a, const M4& b) {
    M4 r{};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a[i * 4 + k] * b[k * 4 + j];
            r[i * 4 + j] = s;
        }
    return r;
}

/// Gauss-Jordan inverse with partial pivoting; false when singular.
bool Invert(const M4& m, M4* out) {
    double a[4][8];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 8; ++j) a[i][j] = j < 4 ? m[i * 4 + j] : (j - 4 == i ? 1 : 0);
    for (int c = 0; c < 4; ++c) {
        int p = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
        if (std::abs(a[p][c]) < 1e-300) return false;
        for (int j = 0; j < 8; ++j) std::swap(a[c][j], a[p][j]);
        double inv = 1.0 / a[c][c];
        for (int j = 0; j < 8; ++j) a[c][j] *= inv;
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            double f = a[r][c];
            for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
        }
    }
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) (*out)[i * 4 + j] = a[i][j + 4];
    return true;
}

}  // namespace

Transform::Transform() : m_(Identity()), inv_(Identity()) {}

Transform::Transform(const std::array<double, 16>& rowMajor) : m_(rowMajor) {
    if (!Invert(m_, &inv_)) throw std::invalid_argument("matrix is singular");
}

Transform Transform::Translate(const Vec3& t) {
    return Transform({1, 0, 0, t.x, 0, 1, 0, t.y, 0, 0, 1, t.z, 0, 0, 0, 1});
}

Transform Transform::Scale(const Vec3& s) {
    return Transform({s.x, 0, 0, 0, 0, s.y, 0, 0, 0, 0, s.z, 0, 0, 0, 0, 1});
}

Transform Transform::RotateAxis(int axis, double degrees) {
    double r = degrees * M_PI / 180.0, c = std::cos(r), s = std::sin(r);
    switch (axis) {
        case 0:
            return Transform({1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 0, 0, 1});
        case 1:
            return Transform({c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0, 0, 0, 0, 1});
        default:
            return Transform({c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
    }
}

Transform Transform::operator*(const Transform& rhs) const {
    Transform t;
    t.m_ = Mul(m_, rhs.m_);
    t.inv_ = Mul(rhs.inv_, inv_);
    return t;
}

Transform Transform::Inverse() const {
    Transform t;
    t.m_ = inv_;
    t.inv_ = m_;
    return t;
}

bool Transform::IsIdentity() const { return m_ == Identity(); }

Vec3 Transform::ApplyPoint(const Vec3& p) const {
    double x = p.x, y = p.y, z = p.z;
    double rx = m_[0] * x + m_[1] * y + m_[2] * z + m_[3];
    double ry = m_[4] * x + m_[5] * y + m_[6] * z + m_[7];
    double rz = m_[8] * x + m_[9] * y + m_[10] * z + m_[11];
    double rw = m_[12] * x + m_[13] * y + m_[14] * z + m_[15];
    return Vec3(float(rx / rw), float(ry / rw), float(rz / rw));
}

Vec3 Transform::ApplyVector(const Vec3& v) const {
    return Vec3(float(m_[0] * v.x + m_[1] * v.y + m_[2] * v.z),
                float(m_[4] * v.x + m_[5] * v.y + m_[6] * v.z),
                float(m_[8] * v.x + m_[9] * v.y + m_[10] * v.z));
}

Vec3 Transform::ApplyNormal(const Vec3& n) const {
    return Vec3(float(inv_[0] * n.x + inv_[4] * n.y + inv_[8] * n.z),
                float(inv_[1] * n.x + inv_[5] * n.y + inv_[9] * n.z),
                float(inv_[2] * n.x + inv_[6] * n.y + inv_[10] * n.z));
}

bool Transform::SwapsHandedness() const {
    double det = m_[0] * (m_[5] * m_[10] - m_[6] * m_[9]) -
                 m_[1] * (m_[4] * m_[10] - m_[6] * m_[8]) +
                 m_[2] * (m_[4] * m_[9] - m_[5] * m_[8]);
    return det < 0;
}

std::ostream& operator<<(std::ostream& os, const Transform& t) {
    os << "Transform[";
    for (int r = 0; r < 4; ++r) {
        os << (r ? "; " : "");
        for (int c = 0; c < 4; ++c) os << (c ? " " : "") << t.m(r, c);
    }
    return os << "]";
}

}  // namespace mlt
