#pragma once
// A 4x4 affine transform in double, row-major, applied to column vectors: the scene-file
// loaders' (Mitsuba's toWorld, glTF's node matrices).
#include "core/math.h"

namespace plc {

struct Mat4d {
  double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  Mat4d operator*(const Mat4d& b) const {
    Mat4d r;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        r.m[i][j] = 0;
        for (int k = 0; k < 4; ++k) r.m[i][j] += m[i][k] * b.m[k][j];
      }
    return r;
  }
  Vec3f point(Vec3f p) const {
    return Vec3f{float(m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3]),
                 float(m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3]),
                 float(m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3])};
  }
  Vec3f vector(Vec3f d) const {
    return Vec3f{float(m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z), float(m[1][0] * d.x + m[1][1] * d.y + m[1][2] * d.z),
                 float(m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z)};
  }
  double det3() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
  // A normal: the inverse transpose of the 3x3 part, as its cofactor matrix times the sign
  // of the determinant (the scale goes with the normalization).
  Vec3f normal(Vec3f n) const {
    double c[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        c[i][j] = m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1];
      }
    double s = det3() < 0 ? -1.0 : 1.0;
    return normalize(Vec3f{float(s * (c[0][0] * n.x + c[0][1] * n.y + c[0][2] * n.z)),
                           float(s * (c[1][0] * n.x + c[1][1] * n.y + c[1][2] * n.z)),
                           float(s * (c[2][0] * n.x + c[2][1] * n.y + c[2][2] * n.z))});
  }
};

}  // namespace plc
