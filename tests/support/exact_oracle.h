#pragma once
// The independent oracle of the kernel tests: det(b-a, c-a, d-a) in GMP
// rationals. Every finite double converts to mpq exactly, so this sign is
// the truth the filtered predicates must reproduce.

#include <cstddef>
#include <cstdint>
#include <map>

#include <gmpxx.h>

#include "kernel/exact/sign.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm::test {

/// det(b-a, c-a, d-a), six times the tet's signed volume, exactly.
inline mpq_class rational_det(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  mpq_class m[3][3];
  for (int i = 0; i < 3; ++i) {
    const mpq_class ai(a[i]);
    m[0][i] = mpq_class(b[i]) - ai;
    m[1][i] = mpq_class(c[i]) - ai;
    m[2][i] = mpq_class(d[i]) - ai;
  }
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

inline Sign rational_orientation(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  const int s = sgn(rational_det(a, b, c, d));
  return s > 0 ? Sign::Positive : s < 0 ? Sign::Negative : Sign::Zero;
}

/// rational_det of tet t of m (six times its signed volume).
inline mpq_class rational_tet_det(const TetMesh& m, std::size_t t) {
  const Tet& q = m.tets[t];
  return rational_det(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]);
}

/// Per label, the sum of its tets' rational_tet_det (six times its signed
/// volume): what a split that keeps every label's region must keep.
inline std::map<std::int32_t, mpq_class> rational_label_volumes(const TetMesh& m) {
  std::map<std::int32_t, mpq_class> v;
  for (std::size_t t = 0; t < m.tets.size(); ++t) v[m.labels[t]] += rational_tet_det(m, t);
  return v;
}

/// The tets of m that are not strictly positive, by the rational sign.
inline std::size_t oracle_non_positive(const TetMesh& m) {
  std::size_t n = 0;
  for (const Tet& k : m.tets)
    n += rational_orientation(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]) != Sign::Positive;
  return n;
}

}  // namespace vsdm::test
