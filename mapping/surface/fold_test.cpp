#include "mapping/surface/fold_test.h"

#include <algorithm>

#include "kernel/exact/orientation.h"

namespace vsdm {

bool FoldTest::folded(const Point3& a, const Point3& b, const Point3& c) const {
  if (centre_) return orientation(*centre_, a, b, c) != Sign::Positive;
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const Point3 g{(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0, (a[2] + b[2] + c[2]) / 3.0};
  const Point3 m = target_.normal(g);
  return !(n[0] * m[0] + n[1] * m[1] + n[2] * m[2] > 0.0);
}

FoldCensus FoldTest::census(const std::vector<Point3>& points, const std::vector<Triangle>& triangles) const {
  FoldCensus c;
  c.exact = exact();
  c.faces = triangles.size();
  if (centre_) {
    const FaceOrientationCensus e = face_orientation_census(points, triangles, *centre_);
    c.positive = e.positive;
    c.zero = e.zero;
    c.negative = e.negative;
    c.folded_ids = e.negative_ids;
    c.folded_ids.insert(c.folded_ids.end(), e.zero_ids.begin(), e.zero_ids.end());
    std::sort(c.folded_ids.begin(), c.folded_ids.end());
    return c;
  }
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& t = triangles[f];
    if (folded(points[t[0]], points[t[1]], points[t[2]])) {
      ++c.negative;
      c.folded_ids.push_back(static_cast<std::int32_t>(f));
    } else {
      ++c.positive;
    }
  }
  return c;
}

std::size_t FoldTest::count(const std::vector<Point3>& points, const std::vector<Triangle>& triangles) const {
  if (centre_) return face_orientation_census(points, triangles, *centre_).folded();
  std::size_t n = 0;
  for (const Triangle& t : triangles) n += folded(points[t[0]], points[t[1]], points[t[2]]) ? 1 : 0;
  return n;
}

}  // namespace vsdm
