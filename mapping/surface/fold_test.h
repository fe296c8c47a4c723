#pragma once
// The foldover test of mSDM (section 2, step m2) for a surface mapped onto a
// target, in one place.
//
// Star-shaped target (a centre o is known): a face (a, b, c) of the
// outward-oriented surface is folded iff orientation(o, a, b, c) is not
// Positive, an exact predicate on the binary64 positions.
// Other targets (a mesh not certified star-shaped): a face is taken as
// folded when its normal (b - a) x (c - a) does not point along the
// target's outward normal at the point closest to its centroid (dot <= 0).
// That test is binary64 and NOT exact; it guides the stages, and no
// certificate is issued from it.

#include <optional>
#include <vector>

#include "kernel/exact/surface_predicates.h"
#include "mapping/target/target_surface.h"

namespace vsdm {

struct FoldCensus {
  bool exact = false;
  std::size_t faces = 0;
  std::size_t positive = 0;  ///< not folded
  std::size_t zero = 0;      ///< exact test only: seen edge-on from the centre
  std::size_t negative = 0;  ///< folded (exact: facing the centre)
  std::vector<std::int32_t> folded_ids;  ///< every folded face (zero and negative), ascending
  std::size_t folded() const { return zero + negative; }
};

class FoldTest {
 public:
  explicit FoldTest(const TargetSurface& target) : target_(target), centre_(target.star_centre()) {}

  bool exact() const { return centre_.has_value(); }
  const std::optional<Point3>& centre() const { return centre_; }

  /// Whether the face (a, b, c) is folded (see above).
  bool folded(const Point3& a, const Point3& b, const Point3& c) const;
  /// Every face of the surface.
  FoldCensus census(const std::vector<Point3>& points, const std::vector<Triangle>& triangles) const;
  /// The number of folded faces (no ids kept).
  std::size_t count(const std::vector<Point3>& points, const std::vector<Triangle>& triangles) const;

 private:
  const TargetSurface& target_;
  std::optional<Point3> centre_;
};

}  // namespace vsdm
