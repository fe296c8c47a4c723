#include "kernel/generate/cube_mesh.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include "kernel/exact/orientation.h"

namespace vsdm {
namespace {

// The 6 tets of a cell: each follows a monotone path 0 -> 7 through the cell
// corners (bit 0 = x, bit 1 = y, bit 2 = z), so neighbouring cells agree on
// the split of every shared face.
constexpr int kPaths[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                              {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};

}  // namespace

TetMesh make_cube_mesh(const CubeMeshOptions& o) {
  if (o.n < 1 || o.n > 1000) throw std::invalid_argument("make_cube_mesh: n must be in [1, 1000]");
  const int n = o.n;
  const double h = o.size / n;
  const auto vid = [n](int i, int j, int k) {
    return static_cast<std::int64_t>(i) + (n + 1) * (static_cast<std::int64_t>(j) + (n + 1) * k);
  };
  const std::int64_t nv = static_cast<std::int64_t>(n + 1) * (n + 1) * (n + 1);
  std::vector<std::int32_t> new_id(static_cast<std::size_t>(nv), -1);
  // The monotone paths alternate in orientation: decide each one's sign once
  // on the unit cell (before any jitter) so that every tet comes out positive.
  bool swap_path[6];
  for (int p = 0; p < 6; ++p) {
    Point3 c[4];
    for (int q = 0; q < 4; ++q) {
      const int b = kPaths[p][q];
      c[q] = {double(b & 1), double((b >> 1) & 1), double((b >> 2) & 1)};
    }
    swap_path[p] = orientation(c[0], c[1], c[2], c[3]) == Sign::Negative;
  }
  TetMesh m;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (o.keep_cell && !o.keep_cell(i, j, k)) continue;
        std::int64_t corner[8];
        for (int c = 0; c < 8; ++c) corner[c] = vid(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        for (int p = 0; p < 6; ++p) {
          const int* path = kPaths[p];
          Tet t{};
          for (int q = 0; q < 4; ++q) {
            std::int32_t& id = new_id[static_cast<std::size_t>(corner[path[q]])];
            if (id < 0) id = static_cast<std::int32_t>(new_id.size());  // mark used
            t[q] = static_cast<std::int32_t>(corner[path[q]]);
          }
          if (swap_path[p]) std::swap(t[2], t[3]);
          m.tets.push_back(t);
          m.labels.push_back(o.label);
        }
      }
  // Renumber the used vertices in grid order (deterministic).
  std::int32_t next = 0;
  for (std::int64_t v = 0; v < nv; ++v)
    if (new_id[static_cast<std::size_t>(v)] >= 0) new_id[static_cast<std::size_t>(v)] = next++;
  m.points.resize(static_cast<std::size_t>(next));
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-o.jitter * h, o.jitter * h);
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const std::int32_t id = new_id[static_cast<std::size_t>(vid(i, j, k))];
        if (id < 0) continue;
        Point3 p{o.origin[0] + i * h, o.origin[1] + j * h, o.origin[2] + k * h};
        const bool interior = i > 0 && j > 0 && k > 0 && i < n && j < n && k < n;
        if (o.jitter > 0 && interior)
          for (double& x : p) x += u(rng);
        m.points[static_cast<std::size_t>(id)] = p;
      }
  for (Tet& t : m.tets)
    for (auto& v : t) v = new_id[static_cast<std::size_t>(v)];
  return m;
}

std::size_t glue_tet(TetMesh& mesh, const std::array<std::int32_t, 3>& f, double height, std::int32_t label) {
  const Point3& a = mesh.points.at(f[0]);
  const Point3& b = mesh.points.at(f[1]);
  const Point3& c = mesh.points.at(f[2]);
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0)) throw std::invalid_argument("glue_tet: degenerate face");
  Point3 apex;
  for (int i = 0; i < 3; ++i) apex[i] = (a[i] + b[i] + c[i]) / 3.0 + height * n[i] / len;
  mesh.points.push_back(apex);
  mesh.tets.push_back({f[0], f[1], f[2], static_cast<std::int32_t>(mesh.points.size() - 1)});
  mesh.labels.push_back(label);
  return mesh.tets.size() - 1;
}

void flip_tet(TetMesh& mesh, std::size_t t) {
  Tet& k = mesh.tets.at(t);
  std::swap(k[2], k[3]);
}

}  // namespace vsdm
