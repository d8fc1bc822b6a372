// Small fixed-size vector and matrix types for the camera. Plain value types with no GL
// dependency, so the camera maths can be tested without a context.
#pragma once
#include <array>
#include <cmath>

namespace perigran::render {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator-(Vec3 a) {
  return {-a.x, -a.y, -a.z};
}
inline Vec3 operator*(double s, Vec3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline Vec3 operator*(Vec3 a, double s) {
  return s * a;
}
inline double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3 a) {
  return std::sqrt(dot(a, a));
}
inline Vec3 normalized(Vec3 a) {
  const double n = length(a);
  return n > 0 ? (1.0 / n) * a : a;
}

struct Vec4 {
  double x = 0, y = 0, z = 0, w = 0;
};

// Column-major 4x4 matrix, the layout glUniformMatrix4fv expects with transpose = GL_FALSE.
struct Mat4 {
  std::array<double, 16> m{}; // m[column * 4 + row]

  static Mat4 identity() {
    Mat4 r;
    for (int i = 0; i < 4; ++i)
      r.at(i, i) = 1.0;
    return r;
  }
  double& at(int row, int column) { return m[column * 4 + row]; }
  double at(int row, int column) const { return m[column * 4 + row]; }

  std::array<float, 16> as_floats() const {
    std::array<float, 16> f{};
    for (int i = 0; i < 16; ++i)
      f[i] = static_cast<float>(m[i]);
    return f;
  }
};

inline Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 r;
  for (int row = 0; row < 4; ++row)
    for (int column = 0; column < 4; ++column) {
      double s = 0;
      for (int k = 0; k < 4; ++k)
        s += a.at(row, k) * b.at(k, column);
      r.at(row, column) = s;
    }
  return r;
}

inline Vec4 operator*(const Mat4& a, Vec4 v) {
  const double in[4] = {v.x, v.y, v.z, v.w};
  double out[4] = {0, 0, 0, 0};
  for (int row = 0; row < 4; ++row)
    for (int k = 0; k < 4; ++k)
      out[row] += a.at(row, k) * in[k];
  return {out[0], out[1], out[2], out[3]};
}

} // namespace perigran::render
