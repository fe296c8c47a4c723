#pragma once
// Exact predicates on triangle surfaces seen from a point: the orientation
// census of a surface's faces about a centre (the mSDM foldover test for a
// star-shaped target, section 2 step m2), where a ray from that centre
// crosses a triangle, and the certificate that the radial projection of a
// closed surface from the centre is a bijection onto the sphere of
// directions.
//
// Every decision is an exact sign on the binary64 input (CGAL's filtered
// orientation predicate, as in orientation.h); nothing here constructs a
// point. Inputs must be finite (std::invalid_argument otherwise).
//
// The face test, for a triangle (a, b, c) of an outward-oriented surface and
// a centre o:
//
//            c
//           / \         orientation(o, a, b, c) > 0: o lies behind the
//          /   \        face, i.e. the face looks away from o. A face of a
//         a-----b       closed surface mapped onto a target star-shaped
//            .          about o is folded exactly when this is not
//            o          Positive (zero: seen edge-on, also folded).

#include <cstdint>
#include <vector>

#include "kernel/exact/sign.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

/// The sign of every face (a, b, c) of a surface as orientation(o, a, b, c).
struct FaceOrientationCensus {
  std::size_t positive = 0;
  std::size_t zero = 0;
  std::size_t negative = 0;
  std::vector<std::int32_t> zero_ids;      ///< every face seen edge-on, ascending
  std::vector<std::int32_t> negative_ids;  ///< every face looking towards o, ascending

  std::size_t total() const { return positive + zero + negative; }
  /// Faces that are not strictly positive: the folded faces of mSDM.
  std::size_t folded() const { return zero + negative; }
  bool all_positive() const { return total() > 0 && positive == total(); }
};

/// Exact census of orientation(o, a, b, c) over every triangle. Indices must
/// be in range (std::invalid_argument otherwise).
FaceOrientationCensus face_orientation_census(const std::vector<Point3>& points,
                                              const std::vector<Triangle>& triangles, const Point3& o);

/// Where the ray from o through r (the points o + t (r - o), t > 0) meets the
/// triangle (a, b, c).
enum class RayCrossing {
  Miss,          ///< no common point
  Front,         ///< through the open triangle, which looks away from o (orientation(o,a,b,c) > 0)
  Back,          ///< through the open triangle, which looks towards o (orientation(o,a,b,c) < 0)
  Degenerate,    ///< through an edge or a vertex of the triangle: the ray is not generic for it
  EdgeOn,        ///< the triangle's plane contains o (orientation zero): undecided here
};

const char* to_string(RayCrossing c);

/// Exact classification. r must differ from o (std::invalid_argument).
/// For a triangle not edge-on, the ray meets it iff r lies in the closed
/// cone from o over it: the three signs orientation(o, a, b, r),
/// orientation(o, b, c, r), orientation(o, c, a, r) all have the triangle's
/// sign (Front/Back), or are that sign or zero (Degenerate), else Miss.
RayCrossing ray_triangle_crossing(const Point3& o, const Point3& r, const Point3& a, const Point3& b,
                                  const Point3& c);

struct RayCrossingCount {
  std::size_t front = 0, back = 0;
  std::size_t degenerate = 0;  ///< faces the ray touches at an edge or vertex
  std::size_t edge_on = 0;     ///< faces whose plane contains o
  std::vector<std::int32_t> front_ids;  ///< the faces crossed front-first, ascending
  /// Every face counted exactly: the ray is generic for this surface.
  bool generic() const { return degenerate == 0 && edge_on == 0; }
};

/// Classifies the ray from o through r against every triangle.
RayCrossingCount count_ray_crossings(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                     const Point3& o, const Point3& r);

/// The certificate that the radial projection from o of a closed oriented
/// surface is a bijection onto the sphere of directions (so the surface is
/// an embedded sphere, star-shaped about o): every face strictly positive
/// about o, and a generic ray from o crossing the surface exactly once.
/// Why this suffices: with every face positive, the projection is a local
/// homeomorphism away from the vertices and preserves orientation, so it is
/// a branched covering whose degree is the number of crossings of any
/// generic ray; degree one means no branching and a bijection.
/// The surface must be a closed, oriented 2-manifold of genus 0 (the caller
/// checks that combinatorially, kernel/mesh/surface_topology.h).
enum class StarVerdict {
  Bijective,        ///< certified
  FoldedFaces,      ///< some face is not strictly positive about o
  WrongDegree,      ///< every face positive, but a generic ray crosses other than exactly once
  NoGenericRay,     ///< every ray tried touched an edge or vertex (not expected in practice)
  Empty,            ///< no triangle
};

const char* to_string(StarVerdict v);

struct StarCertificate {
  StarVerdict verdict = StarVerdict::Empty;
  FaceOrientationCensus faces;
  Point3 ray_through{0.0, 0.0, 0.0};   ///< the point r of the generic ray used (when faces were positive)
  std::size_t rays_tried = 0;
  std::size_t crossings = 0;           ///< front crossings of that ray (back crossings are 0 then)
  bool bijective() const { return verdict == StarVerdict::Bijective; }
};

/// Certifies as described above. The rays tried go from o through o + d for
/// a fixed sequence of non-axis-aligned directions d scaled to the surface's
/// size (deterministic); up to max_rays of them.
StarCertificate certify_radial_bijection(const std::vector<Point3>& points, const std::vector<Triangle>& triangles,
                                         const Point3& o, std::size_t max_rays = 16);

}  // namespace vsdm
