#pragma once
// A closed genus-0 triangle mesh as the target surface. phi is the closest
// point on the triangles (CGAL AABB tree, binary64 constructions: not
// exact, within rounding of the true closest point).
//
// Star-shapedness is decided exactly: the mesh is star-shaped about a centre
// o when certify_radial_bijection (kernel/exact/surface_predicates.h) certifies
// its radial projection from o. o is the caller's centre or, by default, the
// centroid of the enclosed volume. Then mapped faces are tested for
// foldovers exactly against o, as for a sphere. When the certificate fails,
// the target has no star centre and foldovers can only be estimated (a
// mapped face whose normal points against the target's normal at its
// centroid), which is not exact: no bijectivity certificate is issued.

#include <memory>
#include <vector>

#include "kernel/exact/surface_predicates.h"
#include "kernel/mesh/topology.h"
#include "mapping/target/target_surface.h"

namespace vsdm {

class MeshTarget final : public TargetSurface {
 public:
  /// The surface must be one closed, manifold, consistently oriented
  /// component of genus 0 with finite coordinates (std::invalid_argument
  /// otherwise, naming what is wrong). An inward-oriented surface is
  /// reversed (flipped() says so).
  MeshTarget(std::vector<Point3> points, std::vector<Triangle> triangles, std::optional<Point3> centre = std::nullopt);
  ~MeshTarget() override;
  MeshTarget(const MeshTarget&) = delete;
  MeshTarget& operator=(const MeshTarget&) = delete;

  const char* kind() const override { return "mesh"; }
  std::string describe() const override;
  Point3 project(const Point3& p) const override;
  double distance(const Point3& p) const override;
  Point3 normal(const Point3& p) const override;
  Point3 sample(Rng& rng) const override;
  double size() const override { return size_; }
  double thickness() const override;
  Frame principal_frame() const override { return frame_; }
  std::array<Point3, 2> bounds() const override { return bounds_; }
  std::optional<Point3> star_centre() const override;

  /// The centre tested for star-shapedness and its exact certificate.
  const Point3& tested_centre() const { return centre_; }
  const StarCertificate& star_certificate() const { return star_; }
  bool flipped() const { return flipped_; }
  const std::vector<Point3>& points() const { return points_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  double area() const { return cumulative_area_.empty() ? 0.0 : cumulative_area_.back(); }

 private:
  struct Tree;
  std::vector<Point3> points_;
  std::vector<Triangle> triangles_;
  std::vector<double> cumulative_area_;
  std::array<Point3, 2> bounds_{};
  double size_ = 0.0;
  Point3 centre_{};
  StarCertificate star_;
  Frame frame_;
  bool flipped_ = false;
  std::unique_ptr<Tree> tree_;
};

}  // namespace vsdm
