#include "mapping/target/icosphere.h"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace vsdm {

Icosphere make_icosphere(int subdivisions) {
  if (subdivisions < 0 || subdivisions > 9) throw std::invalid_argument("make_icosphere: subdivisions in [0, 9]");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Icosphere m;
  m.points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto normalise = [](Point3& p) {
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double& x : p) x /= l;
  };
  for (Point3& p : m.points) normalise(p);
  for (int k = 0; k < subdivisions; ++k) {
    std::unordered_map<std::uint64_t, std::int32_t> mid;
    auto midpoint = [&](std::int32_t a, std::int32_t b) {
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      Point3 p{0.5 * (m.points[a][0] + m.points[b][0]), 0.5 * (m.points[a][1] + m.points[b][1]),
               0.5 * (m.points[a][2] + m.points[b][2])};
      normalise(p);
      const auto id = static_cast<std::int32_t>(m.points.size());
      m.points.push_back(p);
      mid.emplace(key, id);
      return id;
    };
    std::vector<Triangle> next;
    next.reserve(4 * m.triangles.size());
    for (const Triangle& f : m.triangles) {
      const std::int32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  return m;
}

}  // namespace vsdm
