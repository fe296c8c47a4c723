// Tests of mapping/pipeline/surface_constraints.h: method 2's surface floor.
#include "mapping/pipeline/surface_constraints.h"

#include <catch2/catch.hpp>

namespace {

using vsdm::Point3;
using vsdm::TetMesh;

// A square fan of four triangles around vertex 0 in the plane z = 0: the
// model with its corners at distance 1, the map with corner 1 pulled to
// (0.004, 0, 0). There the two triangles at corner 1 are below the floor:
// their angle at the far corner (2 or 4) is atan(0.004) = 0.23 degrees
// against the model's 45, a ratio of 0.0051, a tenth of the angle floor of
// 0.05 (their area share, 0.002 / 1.004 against 1/4, is below 0.01 too).
struct Fan {
  TetMesh model, mapped;
  std::vector<vsdm::ConstrainedSurface> surfaces;
  Fan() {
    model.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
    mapped.points = model.points;
    mapped.points[1] = {0.004, 0, 0};
    surfaces.push_back({nullptr, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}}});
  }
};

}  // namespace

TEST_CASE("the surface floor refuses a slide that lowers a ring below it, and takes one that raises it", "[surface_floor]") {
  const Fan f;
  const vsdm::SurfaceFloor floor(f.model, f.mapped, f.surfaces, vsdm::AngleAreaOptions{});
  const std::vector<Point3>& x = f.mapped.points;
  // Corner 1, on the two triangles below the floor: closer to the centre
  // is worse, and refused; farther is better, and taken, above the floor
  // or still below it.
  CHECK_FALSE(floor.accepts(1, {0.003, 0, 0}, x));
  CHECK(floor.accepts(1, {0.005, 0, 0}, x));
  CHECK(floor.accepts(1, {0.5, 0, 0}, x));
  // Corner 3, whose triangles are above the floor: a slide that keeps them
  // there is taken, one that takes them below it is refused.
  CHECK(floor.accepts(3, {-1.1, 0, 0}, x));
  CHECK_FALSE(floor.accepts(3, {-0.001, 0, 0}, x));
}
