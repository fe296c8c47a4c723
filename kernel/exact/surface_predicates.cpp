// One of the few translation units that include CGAL: exact orientation
// signs of surface faces about a point and of rays from it. Like census.cpp,
// it calls the filtered predicate directly so that it is inlined into the
// loops over every face.
#include "kernel/exact/surface_predicates.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace vsdm {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = Epick::Point_3;

P3 to_cgal(const Point3& p) { return P3(p[0], p[1], p[2]); }

Sign to_sign(CGAL::Orientation o) {
  return o == CGAL::POSITIVE ? Sign::Positive : o == CGAL::NEGATIVE ? Sign::Negative : Sign::Zero;
}

bool finite(const Point3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

void check_finite(const Point3& p, const char* who) {
  if (!finite(p)) throw std::invalid_argument(std::string(who) + ": non-finite coordinate");
}

void check_surface(const std::vector<Point3>& points, const std::vector<Triangle>& triangles, const char* who) {
  for (const Point3& p : points) check_finite(p, who);
  const auto n = static_cast<std::int64_t>(points.size());
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (const std::int32_t v : triangles[f])
      if (v < 0 || v >= n)
        throw std::invalid_argument(std::string(who) + ": triangle " + std::to_string(f) +
                                    " has an out-of-range vertex index");
}

// The classification of ray_triangle_crossing on CGAL points, without checks.
RayCrossing classify(const P3& o, const P3& r, const P3& a, const P3& b, const P3& c) {
  const CGAL::Orientation face = CGAL::orientation(o, a, b, c);
  if (face == CGAL::COPLANAR) return RayCrossing::EdgeOn;
  // r - o = alpha (a-o) + beta (b-o) + gamma (c-o); the signs of gamma,
  // alpha, beta are these three orientations times the face's sign.
  const CGAL::Orientation s[3] = {CGAL::orientation(o, a, b, r), CGAL::orientation(o, b, c, r),
                                  CGAL::orientation(o, c, a, r)};
  bool any_zero = false;
  for (const CGAL::Orientation x : s) {
    if (x == CGAL::COPLANAR) any_zero = true;
    else if (x != face) return RayCrossing::Miss;
  }
  if (any_zero) return RayCrossing::Degenerate;
  return face == CGAL::POSITIVE ? RayCrossing::Front : RayCrossing::Back;
}

}  // namespace

FaceOrientationCensus face_orientation_census(const std::vector<Point3>& points,
                                              const std::vector<Triangle>& triangles, const Point3& o) {
  check_finite(o, "face_orientation_census");
  check_surface(points, triangles, "face_orientation_census");
  FaceOrientationCensus c;
  const P3 po = to_cgal(o);
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& t = triangles[f];
    const Sign s = to_sign(CGAL::orientation(po, to_cgal(points[t[0]]), to_cgal(points[t[1]]), to_cgal(points[t[2]])));
    if (s == Sign::Positive) {
      ++c.positive;
    } else if (s == Sign::Negative) {
      ++c.negative;
      c.negative_ids.push_back(static_cast<std::int32_t>(f));
    } else {
      ++c.zero;
      c.zero_ids.push_back(static_cast<std::int32_t>(f));
    }
  }
  return c;
}

const char* to_string(RayCrossing c) {
  switch (c) {
    case RayCrossing::Miss: return "miss";
    case RayCrossing::Front: return "front";
    case RayCrossing::Back: return "back";
    case RayCrossing::Degenerate: return "degenerate";
    case RayCrossing::EdgeOn: return "edge-on";
  }
  return "?";
}

RayCrossing ray_triangle_crossing(const Point3& o, const Point3& r, const Point3& a, const Point3& b,
                                  const Point3& c) {
  for (const Point3* p : {&o, &r, &a, &b, &c}) check_finite(*p, "ray_triangle_crossing");
  if (o == r) throw std::invalid_argument("ray_triangle_crossing: the ray's points coincide");
  return classify(to_cgal(o), to_cgal(r), to_cgal(a), to_cgal(b), to_cgal(c));
}

RayCrossingCount count_ray_crossings(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                     const Point3& o, const Point3& r) {
  check_finite(o, "count_ray_crossings");
  check_finite(r, "count_ray_crossings");
  if (o == r) throw std::invalid_argument("count_ray_crossings: the ray's points coincide");
  check_surface(points, triangles, "count_ray_crossings");
  RayCrossingCount n;
  const P3 po = to_cgal(o), pr = to_cgal(r);
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const Triangle& t = triangles[f];
    switch (classify(po, pr, to_cgal(points[t[0]]), to_cgal(points[t[1]]), to_cgal(points[t[2]]))) {
      case RayCrossing::Miss: break;
      case RayCrossing::Front:
        ++n.front;
        n.front_ids.push_back(static_cast<std::int32_t>(f));
        break;
      case RayCrossing::Back: ++n.back; break;
      case RayCrossing::Degenerate: ++n.degenerate; break;
      case RayCrossing::EdgeOn: ++n.edge_on; break;
    }
  }
  return n;
}

const char* to_string(StarVerdict v) {
  switch (v) {
    case StarVerdict::Bijective: return "bijective";
    case StarVerdict::FoldedFaces: return "folded faces";
    case StarVerdict::WrongDegree: return "wrong degree";
    case StarVerdict::NoGenericRay: return "no generic ray found";
    case StarVerdict::Empty: return "empty surface";
  }
  return "?";
}

StarCertificate certify_radial_bijection(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                         const Point3& o, std::size_t max_rays) {
  StarCertificate cert;
  cert.faces = face_orientation_census(points, triangles, o);
  if (triangles.empty()) return cert;
  if (!cert.faces.all_positive()) {
    cert.verdict = StarVerdict::FoldedFaces;
    return cert;
  }
  // The ray's length only needs to keep r distinct from o in binary64; the
  // surface's extent about o is a natural, scale-free choice.
  double extent = 0.0;
  for (const Point3& p : points)
    for (int i = 0; i < 3; ++i) extent = std::max(extent, std::fabs(p[i] - o[i]));
  if (!(extent > 0.0)) extent = 1.0;
  cert.verdict = StarVerdict::NoGenericRay;
  for (std::size_t k = 0; k < max_rays; ++k) {
    // Directions on a golden-angle spiral, shifted off the axes and the
    // coordinate planes, where structured meshes put their edges.
    const double u = 1.0 - 2.0 * (static_cast<double>(k) + 0.5) / static_cast<double>(max_rays) * 0.937;
    const double phi = 2.399963229728653 * static_cast<double>(k) + 0.3183098861837907;
    const double s = std::sqrt(std::max(0.0, 1.0 - u * u));
    const Point3 d{s * std::cos(phi) + 0.0123456789, s * std::sin(phi) - 0.0271828183, u + 0.0314159265};
    Point3 r{o[0] + extent * d[0], o[1] + extent * d[1], o[2] + extent * d[2]};
    if (!finite(r) || r == o) continue;
    ++cert.rays_tried;
    const RayCrossingCount n = count_ray_crossings(points, triangles, o, r);
    if (!n.generic()) continue;
    cert.ray_through = r;
    cert.crossings = n.front;
    // Every face is positive, so no crossing is a back crossing.
    cert.verdict = n.front == 1 && n.back == 0 ? StarVerdict::Bijective : StarVerdict::WrongDegree;
    return cert;
  }
  return cert;
}

}  // namespace vsdm
