#include "mapping/pipeline/surface_constraints.h"

#include <algorithm>

#include "kernel/exact/orientation.h"
#include "mapping/metrics/tet_quality.h"

namespace vsdm {

SubSurface sub_surface(std::size_t vertices, const std::vector<Triangle>& tris) {
  SubSurface s;
  s.local.assign(vertices, -1);
  for (const Triangle& t : tris)
    for (const std::int32_t v : t)
      if (s.local[v] < 0) {
        s.local[v] = static_cast<std::int32_t>(s.global.size());
        s.global.push_back(v);
      }
  for (const Triangle& t : tris) s.triangles.push_back({s.local[t[0]], s.local[t[1]], s.local[t[2]]});
  return s;
}

ConstrainedTets::ConstrainedTets(const TetMesh& mesh, const MeshTopology& topo, const std::vector<std::uint8_t>& constrained)
    : mesh_(mesh), ball_(mesh.points.size()) {
  for (std::size_t v = 0; v < mesh.points.size(); ++v) {
    if (!constrained[v]) continue;
    for (const std::int32_t t : topo.one_ball(static_cast<std::int32_t>(v))) {
      bool all = true;
      for (const std::int32_t w : mesh.tets[t]) all = all && constrained[w];
      if (all) ball_[v].push_back(t);
    }
  }
}

MoveValidator ConstrainedTets::validator(const SubSurface& s) const {
  return [this, &s](std::int32_t lv, const Point3& proposed, const std::vector<Point3>& pos) {
    const std::int32_t g = s.global[lv];
    int before = 0, after = 0;
    for (const std::int32_t t : ball_[g]) {
      Point3 q[4];
      int at = -1;
      for (int k = 0; k < 4; ++k) {
        const std::int32_t w = mesh_.tets[t][k];
        q[k] = s.local[w] >= 0 ? pos[s.local[w]] : mesh_.points[w];
        if (w == g) at = k;
      }
      before += orientation(q[0], q[1], q[2], q[3]) != Sign::Positive;
      q[at] = proposed;
      after += orientation(q[0], q[1], q[2], q[3]) != Sign::Positive;
    }
    return after <= before;
  };
}

std::size_t ConstrainedTets::non_positive() const {
  std::size_t n = 0;
  std::vector<std::int32_t> seen;
  for (const auto& b : ball_)
    for (const std::int32_t t : b) seen.push_back(t);
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  for (const std::int32_t t : seen) n += tet_orientation(mesh_, static_cast<std::size_t>(t)) != Sign::Positive;
  return n;
}

SurfaceFloor::SurfaceFloor(const TetMesh& model, const TetMesh& mapped, const std::vector<ConstrainedSurface>& surfaces,
                           const AngleAreaOptions& floor)
    : surfaces_(surfaces), area_floor_(floor.area_floor), angle_floor_(floor.angle_floor), refs_(mapped.points.size()) {
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    shape0_.push_back(face_shapes(model.points, surfaces[s].triangles));
    const double total = total_area(shape0_.back());
    for (FaceShape& f : shape0_.back()) f.area /= total;
    total1_.push_back(total_area(face_shapes(mapped.points, surfaces[s].triangles)));
    for (std::size_t f = 0; f < surfaces[s].triangles.size(); ++f)
      for (const std::int32_t v : surfaces[s].triangles[f]) refs_[v].push_back({s, f});
  }
}

bool SurfaceFloor::accepts(std::int32_t v, const Point3& p, const std::vector<Point3>& x) const {
  // At or above the floor, or not below where the ring is now (asked only
  // when needed: this runs for every trial slide).
  const double after = ring(v, p, x);
  return after >= 1.0 || after >= ring(v, x[v], x);
}

double SurfaceFloor::ring(std::int32_t v, const Point3& p, const std::vector<Point3>& x) const {
  double m = 1.0;
  for (const auto& [s, f] : refs_[v]) {
    const Triangle& t = surfaces_[s].triangles[f];
    const FaceShape now = face_shape(t[0] == v ? p : x[t[0]], t[1] == v ? p : x[t[1]], t[2] == v ? p : x[t[2]]);
    m = std::min(m, triangle_floor_ratio(shape0_[s][f], 1.0, now, total1_[s], area_floor_, angle_floor_));
  }
  return m;
}

}  // namespace vsdm
