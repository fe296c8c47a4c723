// The exact census. It includes CGAL itself (instead of calling
// vsdm::orientation per tet) so that the filtered predicate is inlined into
// the one loop that runs after every stage.
#include "kernel/exact/census.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "kernel/exact/orientation.h"
#include "kernel/parallel/thread_pool.h"

namespace vsdm {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

void check_mesh(const TetMesh& mesh) {
  if (mesh.labels.size() != mesh.tets.size() && !mesh.labels.empty())
    throw std::invalid_argument("exact_census: labels and tets differ in size");
  for (const Point3& p : mesh.points)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw std::invalid_argument("exact_census: non-finite coordinate");
}

// Builds the census of the tets added (the mesh checked by the caller).
class CensusBuilder {
 public:
  explicit CensusBuilder(const TetMesh& mesh) : mesh_(mesh) {}

  void add(std::size_t t) {
    const Tet& k = mesh_.tets[t];
    const std::size_t n = mesh_.points.size();
    for (int i = 0; i < 4; ++i)
      if (k[i] < 0 || static_cast<std::size_t>(k[i]) >= n)
        throw std::invalid_argument("exact_census: tet " + std::to_string(t) +
                                    " has an out-of-range vertex index");
    const Point3& a = mesh_.points[k[0]];
    const Point3& b = mesh_.points[k[1]];
    const Point3& c = mesh_.points[k[2]];
    const Point3& d = mesh_.points[k[3]];
    const CGAL::Orientation o =
        CGAL::orientation(Epick::Point_3(a[0], a[1], a[2]), Epick::Point_3(b[0], b[1], b[2]),
                          Epick::Point_3(c[0], c[1], c[2]), Epick::Point_3(d[0], d[1], d[2]));
    const auto id = static_cast<std::int32_t>(t);
    if (o == CGAL::POSITIVE) {
      ++c_.positive;
    } else if (o == CGAL::NEGATIVE) {
      ++c_.negative;
      c_.negative_ids.push_back(id);
    } else {
      ++c_.zero;
      c_.zero_ids.push_back(id);
    }
    // Information only: the sign above is the decision, this is a figure.
    const double v = std::fabs(signed_volume_approx(a, b, c, d));
    if (c_.min_abs_volume_tet < 0 || v < c_.min_abs_volume) {
      c_.min_abs_volume = v;
      c_.min_abs_volume_tet = id;
    }
  }

  Census take() { return std::move(c_); }

 private:
  const TetMesh& mesh_;
  Census c_;
};

}  // namespace

Census exact_census(const TetMesh& mesh) {
  check_mesh(mesh);
  CensusBuilder b(mesh);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) b.add(t);
  return b.take();
}

Census exact_census(const TetMesh& mesh, ThreadPool& pool) {
  check_mesh(mesh);
  const std::size_t grain = 1 << 16;
  std::vector<Census> part(ThreadPool::chunk_count(mesh.tets.size(), grain));
  pool.for_chunks(mesh.tets.size(), grain, [&](std::size_t begin, std::size_t end) {
    CensusBuilder b(mesh);
    for (std::size_t t = begin; t < end; ++t) b.add(t);
    part[begin / grain] = b.take();
  });
  // Merged in chunk order: ids stay ascending, and the smallest volume is
  // the first one in tet order, as in the loop above.
  Census c;
  for (Census& p : part) {
    c.positive += p.positive;
    c.zero += p.zero;
    c.negative += p.negative;
    c.zero_ids.insert(c.zero_ids.end(), p.zero_ids.begin(), p.zero_ids.end());
    c.negative_ids.insert(c.negative_ids.end(), p.negative_ids.begin(), p.negative_ids.end());
    if (p.min_abs_volume_tet >= 0 && (c.min_abs_volume_tet < 0 || p.min_abs_volume < c.min_abs_volume)) {
      c.min_abs_volume = p.min_abs_volume;
      c.min_abs_volume_tet = p.min_abs_volume_tet;
    }
  }
  return c;
}

Census exact_census(const TetMesh& mesh, const std::vector<std::int32_t>& tet_ids) {
  check_mesh(mesh);
  CensusBuilder b(mesh);
  for (std::int32_t t : tet_ids) {
    if (t < 0 || static_cast<std::size_t>(t) >= mesh.tets.size())
      throw std::invalid_argument("exact_census: tet id " + std::to_string(t) + " out of range");
    b.add(static_cast<std::size_t>(t));
  }
  Census c = b.take();
  std::sort(c.negative_ids.begin(), c.negative_ids.end());
  std::sort(c.zero_ids.begin(), c.zero_ids.end());
  return c;
}

}  // namespace vsdm
