#include "kernel/exact/float32_census.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vsdm {
namespace {

// Round to nearest float32, ties to even. A double beyond float32's range
// may not be converted by a cast (undefined behaviour), so the overflow is
// decided here: IEEE 754 rounds to infinity from the midpoint between
// FLT_MAX and 2^128 on (that midpoint's even neighbour is 2^128).
double to_float32(double x) {
  constexpr double kOverflow = 0x1p128 - 0x1p103;
  constexpr double kMax = static_cast<double>(std::numeric_limits<float>::max());
  if (std::fabs(x) >= kOverflow) return std::copysign(std::numeric_limits<double>::infinity(), x);
  if (std::fabs(x) > kMax) return std::copysign(kMax, x);  // rounds down to FLT_MAX
  return static_cast<double>(static_cast<float>(x));
}

}  // namespace

TetMesh round_to_float32(const TetMesh& mesh) {
  TetMesh r = mesh;
  for (Point3& p : r.points)
    for (double& x : p) x = std::isfinite(x) ? to_float32(x) : x;
  return r;
}

Float32Census float32_census(const TetMesh& mesh) {
  Float32Census f;
  for (const Point3& p : mesh.points)
    for (const double x : p)
      if (!std::isfinite(x)) throw std::invalid_argument("float32_census: non-finite coordinate");
  const TetMesh r = round_to_float32(mesh);
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
    for (int k = 0; k < 3; ++k) {
      const double x = mesh.points[v][k], y = r.points[v][k];
      f.changed += x != y;
      if (!std::isfinite(y)) ++f.overflow;
      else if (x != 0 && std::fabs(y) < static_cast<double>(std::numeric_limits<float>::min())) ++f.subnormal;
    }
  if (f.overflow > 0) return f;
  f.census = exact_census(r);
  f.census_ran = true;
  return f;
}

}  // namespace vsdm
