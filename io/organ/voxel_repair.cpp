#include "io/organ/voxel_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <unordered_map>

namespace vsdm {
namespace {

using voxel_grid::decode;
using voxel_grid::for_all_neighbours;
using voxel_grid::for_face_neighbours;
using voxel_grid::on_border;

void check_dims(const VoxelMask& mask, const GridDims& d, const char* who) {
  if (d.nx < 1 || d.ny < 1 || d.nz < 1 || mask.size() != d.size())
    throw std::invalid_argument(std::string(who) + ": the mask does not match the grid dimensions");
  // Voxel indices are 32-bit in the searches (half the memory traffic).
  if (mask.size() > 0xffffffffu) throw std::invalid_argument(std::string(who) + ": more than 2^32 voxels");
}


// 6-connected components of the mask: the size of each, in order of their
// first voxel, and with comp a component id per voxel (-1 outside).
std::vector<std::size_t> face_components(const VoxelMask& mask, const GridDims& d,
                                         std::vector<std::int32_t>* comp = nullptr) {
  VoxelMask seen;
  if (comp) comp->assign(mask.size(), -1);
  else seen.assign(mask.size(), 0);
  const auto visited = [&](std::size_t v) { return comp ? (*comp)[v] >= 0 : seen[v] != 0; };
  std::vector<std::size_t> sizes;
  std::vector<std::uint32_t> queue;
  for (std::size_t s = 0; s < mask.size(); ++s) {
    if (!mask[s] || visited(s)) continue;
    const std::int32_t c = static_cast<std::int32_t>(sizes.size());
    const auto mark = [&](std::size_t v) {
      if (comp) (*comp)[v] = c;
      else seen[v] = 1;
      queue.push_back(static_cast<std::uint32_t>(v));
    };
    queue.clear();
    mark(s);
    for (std::size_t h = 0; h < queue.size(); ++h) {
      const std::size_t v = queue[h];
      std::int64_t i, j, k;
      decode(d, v, i, j, k);
      for_face_neighbours(d, i, j, k, v, [&](std::size_t w) {
        if (mask[w] && !visited(w)) mark(w);
      });
    }
    sizes.push_back(queue.size());
  }
  return sizes;
}

// Background voxels 26-connected to the grid border (the outside): 1, else 0.
VoxelMask reach_outside(const VoxelMask& mask, const GridDims& d) {
  VoxelMask out(mask.size(), 0);
  std::vector<std::uint32_t> queue;
  for (std::int64_t k = 0; k < d.nz; ++k)
    for (std::int64_t j = 0; j < d.ny; ++j)
      for (std::int64_t i = 0; i < d.nx; ++i) {
        if (!on_border(d, i, j, k)) {
          // Jump over the interior of the row.
          if (i == 0 && d.nx > 2) i = d.nx - 2;
          continue;
        }
        const std::size_t v = static_cast<std::size_t>(i + d.nx * (j + d.ny * k));
        if (!mask[v] && !out[v]) {
          out[v] = 1;
          queue.push_back(static_cast<std::uint32_t>(v));
        }
      }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    std::int64_t i, j, k;
    decode(d, queue[h], i, j, k);
    for_all_neighbours(d, i, j, k, [&](std::size_t w) {
      if (!mask[w] && !out[w]) {
        out[w] = 1;
        queue.push_back(static_cast<std::uint32_t>(w));
      }
    });
  }
  return out;
}

// The cavities: 26-connected components of the background not reaching
// the outside, each as its list of voxels (in order of the first voxel).
std::vector<std::vector<std::uint32_t>> cavity_list(const VoxelMask& mask, const GridDims& d) {
  VoxelMask seen = reach_outside(mask, d);
  std::vector<std::vector<std::uint32_t>> cavities;
  for (std::size_t s = 0; s < mask.size(); ++s) {
    if (mask[s] || seen[s]) continue;
    std::vector<std::uint32_t> c{static_cast<std::uint32_t>(s)};
    seen[s] = 1;
    for (std::size_t h = 0; h < c.size(); ++h) {
      std::int64_t i, j, k;
      decode(d, c[h], i, j, k);
      for_all_neighbours(d, i, j, k, [&](std::size_t w) {
        if (!mask[w] && !seen[w]) {
          seen[w] = 1;
          c.push_back(static_cast<std::uint32_t>(w));
        }
      });
    }
    cavities.push_back(std::move(c));
  }
  return cavities;
}

// Euler characteristic of the 6-adjacency cubical complex: voxels, face-
// adjacent pairs, 2x2 squares, 2x2x2 cubes of the set.
std::int64_t face_euler(const VoxelMask& m, const GridDims& d) {
  const std::size_t sy = static_cast<std::size_t>(d.nx), sz = static_cast<std::size_t>(d.nx * d.ny);
  std::int64_t v = 0, e = 0, f = 0, c = 0;
  for (std::int64_t k = 0; k < d.nz; ++k)
    for (std::int64_t j = 0; j < d.ny; ++j)
      for (std::int64_t i = 0; i < d.nx; ++i) {
        const std::size_t p = static_cast<std::size_t>(i) + sy * static_cast<std::size_t>(j) +
                              sz * static_cast<std::size_t>(k);
        if (!m[p]) continue;
        ++v;
        const bool x = i + 1 < d.nx && m[p + 1];
        const bool y = j + 1 < d.ny && m[p + sy];
        const bool z = k + 1 < d.nz && m[p + sz];
        e += x + y + z;
        const bool xy = x && y && m[p + 1 + sy];
        const bool xz = x && z && m[p + 1 + sz];
        const bool yz = y && z && m[p + sy + sz];
        f += xy + xz + yz;
        if (xy && xz && yz && m[p + 1 + sy + sz]) ++c;
      }
  return v - e + f - c;
}

// Felzenszwalb-Huttenlocher lower envelope of parabolas on one line: d[q] =
// min_p f[p] + (w (q - p))^2; with border, also the virtual features just
// beyond both ends of the line.
void distance_line(const double* f, std::int64_t n, double w, double* d, std::int64_t* v, double* z, bool border) {
  const double w2 = w * w;
  std::int64_t k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (std::int64_t q = 1; q < n; ++q) {
    double s;
    for (;;) {
      const std::int64_t p = v[k];
      s = ((f[q] + w2 * double(q) * double(q)) - (f[p] + w2 * double(p) * double(p))) / (2.0 * w2 * double(q - p));
      // z[0] is -infinity, so this stops at k == 0 at the latest.
      if (s <= z[k]) {
        --k;
        continue;
      }
      break;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (std::int64_t q = 0; q < n; ++q) {
    while (z[k + 1] < double(q)) ++k;
    const double dq = double(q - v[k]);
    d[q] = w2 * dq * dq + f[v[k]];
    if (border) d[q] = std::min({d[q], w2 * double(q + 1) * double(q + 1), w2 * double(n - q) * double(n - q)});
  }
}

// A large finite stand-in for +infinity inside the envelope computation.
constexpr double kFar = 1e30;

}  // namespace

namespace {

// known_no_cavity: the caller has just filled every cavity; components >=
// 0: the caller knows the number of components.
VoxelTopology topology_of(const VoxelMask& mask, const GridDims& d, bool known_no_cavity,
                          std::int64_t components = -1) {
  VoxelTopology t;
  for (std::uint8_t b : mask) t.voxels += b != 0;
  t.components = components >= 0 ? static_cast<std::size_t>(components) : face_components(mask, d).size();
  t.cavities = known_no_cavity ? 0 : cavity_list(mask, d).size();
  t.euler = face_euler(mask, d);
  return t;
}

}  // namespace

VoxelTopology voxel_topology(const VoxelMask& mask, const GridDims& d) {
  check_dims(mask, d, "voxel_topology");
  return topology_of(mask, d, false);
}

ComponentRepair keep_largest_component(VoxelMask& mask, const GridDims& d) {
  check_dims(mask, d, "keep_largest_component");
  ComponentRepair r;
  std::vector<std::int32_t> comp;
  const std::vector<std::size_t> sizes = face_components(mask, d, &comp);
  r.components = sizes.size();
  if (sizes.size() <= 1) {
    r.kept = sizes.empty() ? 0 : sizes[0];
    return r;
  }
  // The first of the largest: deterministic.
  const std::int32_t best = static_cast<std::int32_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  r.kept = sizes[static_cast<std::size_t>(best)];
  for (std::size_t v = 0; v < mask.size(); ++v)
    if (mask[v] && comp[v] != best) {
      mask[v] = 0;
      ++r.removed;
    }
  return r;
}

CavityRepair fill_cavities(VoxelMask& mask, const GridDims& d, const VoxelMask* fillable) {
  check_dims(mask, d, "fill_cavities");
  if (fillable) check_dims(*fillable, d, "fill_cavities");
  CavityRepair r;
  const auto cavities = cavity_list(mask, d);
  r.cavities = cavities.size();
  for (const auto& c : cavities) {
    if (fillable && !std::all_of(c.begin(), c.end(), [&](std::size_t v) { return (*fillable)[v] != 0; })) continue;
    for (std::size_t v : c) mask[v] = 1;
    ++r.filled_cavities;
    r.filled_voxels += c.size();
  }
  return r;
}

std::vector<float> squared_distance_map(const VoxelMask& feature, const GridDims& d,
                                        const std::array<double, 3>& spacing, bool outside_is_feature) {
  check_dims(feature, d, "squared_distance_map");
  const std::size_t n = feature.size();
  std::vector<double> g(n);
  for (std::size_t v = 0; v < n; ++v) g[v] = feature[v] ? 0.0 : kFar;
  const std::int64_t len = std::max({d.nx, d.ny, d.nz});
  std::vector<double> f(static_cast<std::size_t>(len)), out(static_cast<std::size_t>(len)),
      z(static_cast<std::size_t>(len) + 1);
  std::vector<std::int64_t> vv(static_cast<std::size_t>(len));
  const std::int64_t dims[3] = {d.nx, d.ny, d.nz};
  const std::size_t strides[3] = {1, static_cast<std::size_t>(d.nx), static_cast<std::size_t>(d.nx * d.ny)};
  for (int axis = 0; axis < 3; ++axis) {
    const std::int64_t m = dims[axis];
    const std::size_t stride = strides[axis];
    // Every line along `axis`: its start runs over the other two indices.
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    for (std::int64_t u = 0; u < dims[a2]; ++u)
      for (std::int64_t t = 0; t < dims[a1]; ++t) {
        const std::size_t start = static_cast<std::size_t>(t) * strides[a1] + static_cast<std::size_t>(u) * strides[a2];
        for (std::int64_t q = 0; q < m; ++q) f[static_cast<std::size_t>(q)] = g[start + static_cast<std::size_t>(q) * stride];
        distance_line(f.data(), m, spacing[static_cast<std::size_t>(axis)], out.data(), vv.data(), z.data(),
                      outside_is_feature);
        for (std::int64_t q = 0; q < m; ++q) g[start + static_cast<std::size_t>(q) * stride] = out[static_cast<std::size_t>(q)];
      }
  }
  std::vector<float> result(n);
  for (std::size_t v = 0; v < n; ++v)
    result[v] = g[v] >= kFar * 0.5 ? std::numeric_limits<float>::infinity() : static_cast<float>(g[v]);
  return result;
}

namespace {

// The voxels a closing of radius r_mm adds to mask (given the squared
// distance map of the mask): the erosion of the dilation, minus the mask.
VoxelMask closing_additions(const VoxelMask& mask, const std::vector<float>& dist_fg, const GridDims& d,
                            const std::array<double, 3>& spacing, double r_mm, const VoxelMask* fillable) {
  // A small tolerance keeps lattice points at exactly r inside the ball.
  const double r2 = r_mm * r_mm * (1.0 + 1e-9);
  VoxelMask outside_dilation(mask.size());
  for (std::size_t v = 0; v < mask.size(); ++v) outside_dilation[v] = !(static_cast<double>(dist_fg[v]) <= r2);
  const std::vector<float> dist_out = squared_distance_map(outside_dilation, d, spacing, true);
  VoxelMask add(mask.size(), 0);
  for (std::size_t v = 0; v < mask.size(); ++v)
    if (!mask[v] && static_cast<double>(dist_out[v]) > r2 && (!fillable || (*fillable)[v])) add[v] = 1;
  return add;
}

}  // namespace

std::size_t close_mask(VoxelMask& mask, const GridDims& d, const std::array<double, 3>& spacing, double radius_mm,
                       const VoxelMask* fillable) {
  check_dims(mask, d, "close_mask");
  if (fillable) check_dims(*fillable, d, "close_mask");
  if (!(radius_mm > 0)) return 0;
  const std::vector<float> dist = squared_distance_map(mask, d, spacing);
  const VoxelMask add = closing_additions(mask, dist, d, spacing, radius_mm, fillable);
  std::size_t added = 0;
  for (std::size_t v = 0; v < mask.size(); ++v)
    if (add[v]) {
      mask[v] = 1;
      ++added;
    }
  return added;
}

namespace {

// Drops the voxels of add that are not 6-connected to orig through add: a
// closing may add isolated voxels, which must not become new components.
// Only the added voxels are searched. Returns how many were dropped.
std::size_t keep_connected_to(VoxelMask& add, const VoxelMask& orig, const GridDims& d) {
  VoxelMask seen(add.size(), 0);
  std::vector<std::uint32_t> queue;
  for (std::size_t v = 0; v < add.size(); ++v) {
    if (!add[v]) continue;
    std::int64_t i, j, k;
    decode(d, v, i, j, k);
    bool touches = false;
    for_face_neighbours(d, i, j, k, v, [&](std::size_t w) { touches = touches || orig[w]; });
    if (touches) {
      seen[v] = 1;
      queue.push_back(static_cast<std::uint32_t>(v));
    }
  }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    const std::size_t v = queue[h];
    std::int64_t i, j, k;
    decode(d, v, i, j, k);
    for_face_neighbours(d, i, j, k, v, [&](std::size_t w) {
      if (add[w] && !seen[w]) {
        seen[w] = 1;
        queue.push_back(static_cast<std::uint32_t>(w));
      }
    });
  }
  std::size_t dropped = 0;
  for (std::size_t v = 0; v < add.size(); ++v)
    if (add[v] && !seen[v]) {
      add[v] = 0;
      ++dropped;
    }
  return dropped;
}

}  // namespace

ClosingRepair close_to_ball(VoxelMask& mask, const GridDims& d, const std::array<double, 3>& spacing, int max_radius,
                            const VoxelMask* fillable, int radius) {
  check_dims(mask, d, "close_to_ball");
  if (fillable) check_dims(*fillable, d, "close_to_ball");
  ClosingRepair out;
  bool have_before = false;
  const double h = std::min({spacing[0], spacing[1], spacing[2]});
  const int first = radius >= 0 ? radius : 0;
  const int last = radius >= 0 ? radius : std::max(0, max_radius);
  std::vector<float> dist;
  std::int64_t components = -1;
  for (int r = first; r <= last; ++r) {
    VoxelMask cand = mask;
    std::size_t closed = 0;
    if (r > 0) {
      if (dist.empty()) dist = squared_distance_map(mask, d, spacing);
      VoxelMask add = closing_additions(mask, dist, d, spacing, r * h, fillable);
      keep_connected_to(add, mask, d);
      for (std::size_t v = 0; v < cand.size(); ++v)
        if (add[v]) {
          cand[v] = 1;
          ++closed;
        }
    }
    // Neither what the closing keeps nor a filled cavity (enclosed by the
    // mask, so face-adjacent to it) makes a new component.
    if (components < 0) components = static_cast<std::int64_t>(face_components(mask, d).size());
    const CavityRepair cr = fill_cavities(cand, d, fillable);
    const VoxelTopology t = topology_of(cand, d, cr.filled_cavities == cr.cavities, components);
    if (r == 0 && cr.filled_voxels == 0) {
      out.before = t;  // nothing changed: the mask itself
      have_before = true;
    }
    if (t.is_ball() || r == last) {
      if (!have_before) out.before = voxel_topology(mask, d);
      mask.swap(cand);
      out.radius = r;
      out.radius_mm = r * h;
      out.closed_voxels = closed;
      out.filled_voxels = cr.filled_voxels;
      out.filled_cavities = cr.filled_cavities;
      out.ball = t.is_ball();
      out.after = t;
      break;
    }
  }
  return out;
}

}  // namespace vsdm
