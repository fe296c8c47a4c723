#include "mapping/certificate/surface_certificate.h"

#include <cmath>
#include <cstdio>

#include "kernel/mesh/surface_topology.h"
#include "mapping/short_number.h"

namespace vsdm {

std::string SurfaceCertificate::verdict() const {
  if (!genus0) return "NOT CERTIFIED: " + topology_problem;
  if (!on_target)
    return "NOT CERTIFIED: vertex " + std::to_string(farthest_vertex) + " is " + short_number(max_distance) +
           " from the target (tolerance " + short_number(tolerance) + ")";
  if (!exact)
    return "NOT CERTIFIED: the target is not star-shaped about a known centre, so no exact bijectivity test "
           "applies (approximate foldover test: " +
           std::to_string(approximate_folds.folded()) + " folded faces)";
  switch (star.verdict) {
    case StarVerdict::Bijective:
      return "CERTIFIED: all " + std::to_string(star.faces.total()) +
             " faces strictly positive about the centre and a generic ray crosses the surface once (exact "
             "predicates); every vertex within " +
             short_number(tolerance) + " of the target";
    case StarVerdict::FoldedFaces:
      return "NOT CERTIFIED: " + std::to_string(star.faces.negative) + " folded and " +
             std::to_string(star.faces.zero) + " edge-on faces about the centre (exact predicates)";
    case StarVerdict::WrongDegree:
      return "NOT CERTIFIED: every face is positive but a generic ray crosses the surface " +
             std::to_string(star.crossings) + " times (it covers the target " + std::to_string(star.crossings) +
             " times)";
    case StarVerdict::NoGenericRay:
      return "NOT CERTIFIED: no generic ray found among " + std::to_string(star.rays_tried) + " tried";
    case StarVerdict::Empty: return "NOT CERTIFIED: empty surface";
  }
  return "NOT CERTIFIED";
}

SurfaceCertificate certify_surface_map(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                       const TargetSurface& target, bool triangles_inward, double relative_tolerance) {
  SurfaceCertificate c;
  c.tolerance = relative_tolerance * target.size();
  bool finite = true;
  for (const Point3& p : points)
    for (const double x : p) finite = finite && std::isfinite(x);
  bool indices = true;
  for (const Triangle& t : triangles)
    for (const std::int32_t v : t) indices = indices && v >= 0 && static_cast<std::size_t>(v) < points.size();
  if (!finite || !indices || triangles.empty()) {
    c.topology_problem = !finite ? "a coordinate is not finite" : !indices ? "a triangle index is out of range"
                                                                             : "no triangle";
    return c;
  }
  const SurfaceTopology topo = analyze_surface(triangles);
  c.genus0 = topo.is_sphere() && topo.vertices == points.size();
  if (!c.genus0) {
    c.topology_problem = topo.vertices != points.size() ? "some vertex is in no triangle"
                                                        : "the surface is not one closed, oriented genus-0 surface";
    return c;
  }
  for (std::size_t v = 0; v < points.size(); ++v) {
    const double raw = target.distance(points[v]);
    const double d = std::isnan(raw) ? HUGE_VAL : raw;
    if (d > c.max_distance) {
      c.max_distance = d;
      c.farthest_vertex = static_cast<std::int32_t>(v);
    }
  }
  c.on_target = c.max_distance <= c.tolerance;
  std::vector<Triangle> outward = triangles;
  if (triangles_inward)
    for (Triangle& t : outward) std::swap(t[1], t[2]);
  const auto centre = target.star_centre();
  c.exact = centre.has_value();
  if (c.exact) {
    c.centre = *centre;
    c.star = certify_radial_bijection(points, outward, *centre);
  } else {
    c.approximate_folds = FoldTest(target).census(points, outward);
  }
  return c;
}

}  // namespace vsdm
