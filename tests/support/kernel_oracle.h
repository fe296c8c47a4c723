#pragma once
// An independent exact oracle for kernel regions, in GMP rationals: the
// closed region P = box intersected with the closed half-spaces is a
// bounded polytope, so it is empty iff no intersection point of three of
// its planes (its vertices) satisfies every constraint; and some point of
// the box is strictly inside every half-space iff every half-space is
// strict at some feasible vertex (their average is then strict for all).
// O(m^4) in the number of planes: for small tests and fuzzing only.

#include <gmpxx.h>

#include <array>
#include <vector>

#include "kernel/link/link_kernel.h"

namespace vsdm::test {

struct QPlane {  // n . p >= d
  mpq_class n[3];
  mpq_class d;
};

inline std::vector<QPlane> oracle_planes(const std::vector<HalfSpace3>& hs, const Box3& box, bool& degenerate) {
  std::vector<QPlane> pl;
  degenerate = false;
  for (const HalfSpace3& h : hs) {
    mpq_class u[3], v[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = mpq_class(h.b[k]) - mpq_class(h.a[k]);
      v[k] = mpq_class(h.c[k]) - mpq_class(h.a[k]);
    }
    QPlane q;
    q.n[0] = u[1] * v[2] - u[2] * v[1];
    q.n[1] = u[2] * v[0] - u[0] * v[2];
    q.n[2] = u[0] * v[1] - u[1] * v[0];
    q.d = q.n[0] * mpq_class(h.a[0]) + q.n[1] * mpq_class(h.a[1]) + q.n[2] * mpq_class(h.a[2]);
    if (q.n[0] == 0 && q.n[1] == 0 && q.n[2] == 0) degenerate = true;
    pl.push_back(q);
  }
  for (int k = 0; k < 3; ++k) {
    QPlane lo, hi;
    for (int j = 0; j < 3; ++j) lo.n[j] = hi.n[j] = 0;
    lo.n[k] = 1;
    lo.d = mpq_class(box.lo[k]);
    hi.n[k] = -1;
    hi.d = -mpq_class(box.hi[k]);
    pl.push_back(lo);
    pl.push_back(hi);
  }
  return pl;
}

/// Empty, Flat, or Interior (meaning: some point of the box is strictly
/// inside every half-space).
inline KernelKind oracle_kernel_kind(const std::vector<HalfSpace3>& hs, const Box3& box) {
  bool degenerate = false;
  const std::vector<QPlane> pl = oracle_planes(hs, box, degenerate);
  std::vector<std::array<mpq_class, 3>> feasible;
  const std::size_t m = pl.size();
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = i + 1; j < m; ++j)
      for (std::size_t k = j + 1; k < m; ++k) {
        const QPlane* r[3] = {&pl[i], &pl[j], &pl[k]};
        // Cramer's rule.
        // Returns mpq_class, not auto: gmpxx expression templates would dangle.
        const auto det3 = [](const mpq_class a[3], const mpq_class b[3], const mpq_class c[3]) -> mpq_class {
          return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0]);
        };
        const mpq_class D = det3(r[0]->n, r[1]->n, r[2]->n);
        if (D == 0) continue;
        std::array<mpq_class, 3> p;
        for (int c = 0; c < 3; ++c) {
          mpq_class rows[3][3];
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) rows[a][b] = b == c ? r[a]->d : r[a]->n[b];
          p[c] = det3(rows[0], rows[1], rows[2]) / D;
        }
        bool ok = true;
        for (const QPlane& q : pl)
          if (q.n[0] * p[0] + q.n[1] * p[1] + q.n[2] * p[2] < q.d) {
            ok = false;
            break;
          }
        if (ok) feasible.push_back(p);
      }
  if (feasible.empty()) return KernelKind::Empty;
  // The average of the feasible vertices lies in the relative interior of P;
  // half-space i holds strictly there iff it holds strictly at one vertex.
  // So some point of the box is strictly inside every half-space iff each
  // half-space is strict at some feasible vertex.
  (void)degenerate;
  for (std::size_t i = 0; i < hs.size(); ++i) {
    bool strict = false;
    for (const auto& p : feasible)
      if (pl[i].n[0] * p[0] + pl[i].n[1] * p[1] + pl[i].n[2] * p[2] > pl[i].d) {
        strict = true;
        break;
      }
    if (!strict) return KernelKind::Flat;
  }
  return KernelKind::Interior;
}

/// Whether p is strictly inside every half-space (exact, in rationals).
inline bool oracle_strictly_inside(const std::vector<HalfSpace3>& hs, const Point3& p) {
  bool degenerate = false;
  const Box3 any{{0, 0, 0}, {0, 0, 0}};
  const std::vector<QPlane> pl = oracle_planes(hs, any, degenerate);
  for (std::size_t i = 0; i < hs.size(); ++i)
    if (!(pl[i].n[0] * mpq_class(p[0]) + pl[i].n[1] * mpq_class(p[1]) + pl[i].n[2] * mpq_class(p[2]) > pl[i].d))
      return false;
  return true;
}

}  // namespace vsdm::test
