#include "io/organ/organ_image.h"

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

// Voxel counts per label, ascending label.
std::vector<std::pair<std::int32_t, std::size_t>> histogram(const LabelImage& img) {
  std::vector<std::size_t> small(65536, 0);
  std::map<std::int32_t, std::size_t> other;
  for (std::int32_t l : img.labels) {
    if (l >= 0 && l < 65536) ++small[static_cast<std::size_t>(l)];
    else ++other[l];
  }
  std::vector<std::pair<std::int32_t, std::size_t>> h;
  for (const auto& kv : other)
    if (kv.first < 0) h.push_back(kv);
  for (std::size_t l = 0; l < small.size(); ++l)
    if (small[l]) h.emplace_back(static_cast<std::int32_t>(l), small[l]);
  for (const auto& kv : other)
    if (kv.first >= 65536) h.push_back(kv);
  return h;
}

std::string mm_text(double mm) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", mm);
  return buf;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string topology_text(const VoxelTopology& t) {
  return plural(t.components, "component", "components") + ", " + plural(t.cavities, "cavity", "cavities") + ", " +
         std::to_string(t.tunnels()) + " tunnel" + (t.tunnels() == 1 ? "" : "s");
}

std::string set_name(const std::vector<std::int32_t>& s) {
  std::string n;
  for (std::size_t i = 0; i < s.size(); ++i) n += (i ? "," : "") + std::to_string(s[i]);
  return n;
}

// Per voxel: how it touches (6-adjacency; beyond the grid is outside).
std::vector<StructureContacts> contacts_of(const LabelImage& img, const std::vector<std::int32_t>& labels) {
  const GridDims d{img.nx, img.ny, img.nz};
  std::vector<StructureContacts> c(labels.size());
  const auto index_of = [&](std::int32_t l) -> int {
    for (std::size_t s = 0; s < labels.size(); ++s)
      if (labels[s] == l) return static_cast<int>(s);
    return -1;
  };
  std::vector<std::map<std::int32_t, std::size_t>> touch(labels.size());
  for (std::size_t s = 0; s < labels.size(); ++s) c[s].label = labels[s];
  for (std::size_t v = 0; v < img.labels.size(); ++v) {
    const int s = index_of(img.labels[v]);
    if (s < 0) continue;
    ++c[static_cast<std::size_t>(s)].voxels;
    std::int64_t i, j, k;
    decode(d, v, i, j, k);
    bool outside = on_border(d, i, j, k);
    std::vector<std::int32_t> others;
    for_face_neighbours(d, i, j, k, v, [&](std::size_t w) {
      const std::int32_t l = img.labels[w];
      if (l == 0) outside = true;
      else if (l != img.labels[v] && index_of(l) >= 0 && std::find(others.begin(), others.end(), l) == others.end())
        others.push_back(l);
    });
    if (outside) ++c[static_cast<std::size_t>(s)].touching_outside;
    for (std::int32_t l : others) ++touch[static_cast<std::size_t>(s)][l];
  }
  for (std::size_t s = 0; s < labels.size(); ++s)
    for (const auto& kv : touch[s]) c[s].touching.emplace_back(kv.first, kv.second);
  return c;
}

// An inclusive voxel box.
struct Box {
  std::int64_t lo[3], hi[3];
  GridDims dims() const { return {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1}; }
};

// The bounding box of the voxels with label `label`, grown by pad and
// clamped to the grid; false when there is none.
bool label_box(const LabelImage& img, std::int32_t label, const std::int64_t pad[3], Box& b) {
  const std::int64_t n[3] = {img.nx, img.ny, img.nz};
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = n[a];
    b.hi[a] = -1;
  }
  for (std::int64_t k = 0; k < img.nz; ++k)
    for (std::int64_t j = 0; j < img.ny; ++j)
      for (std::int64_t i = 0; i < img.nx; ++i)
        if (img.at(i, j, k) == label) {
          const std::int64_t p[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], p[a]);
            b.hi[a] = std::max(b.hi[a], p[a]);
          }
        }
  if (b.hi[0] < 0) return false;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::max<std::int64_t>(0, b.lo[a] - pad[a]);
    b.hi[a] = std::min<std::int64_t>(n[a] - 1, b.hi[a] + pad[a]);
  }
  return true;
}

// The voxels of the box whose label is `label`, as a mask of the box.
VoxelMask box_mask(const LabelImage& img, const Box& b, std::int32_t label) {
  const GridDims d = b.dims();
  VoxelMask m(d.size());
  std::size_t v = 0;
  for (std::int64_t k = b.lo[2]; k <= b.hi[2]; ++k)
    for (std::int64_t j = b.lo[1]; j <= b.hi[1]; ++j)
      for (std::int64_t i = b.lo[0]; i <= b.hi[0]; ++i) m[v++] = img.at(i, j, k) == label;
  return m;
}

// The topology of one label, computed on its box (a margin of one voxel
// without the label gives the same answer as the whole grid).
VoxelTopology label_topology(const LabelImage& img, std::int32_t label) {
  const std::int64_t one[3] = {1, 1, 1};
  Box b;
  if (!label_box(img, label, one, b)) return {};
  return voxel_topology(box_mask(img, b, label), b.dims());
}

VoxelMask mask_of(const LabelImage& img, std::int32_t label) {
  VoxelMask m(img.labels.size());
  for (std::size_t v = 0; v < m.size(); ++v) m[v] = img.labels[v] == label;
  return m;
}

}  // namespace

std::string label_histogram_text(const LabelImage& image, std::size_t max_labels) {
  const auto h = histogram(image);
  std::string s;
  for (std::size_t i = 0; i < h.size() && i < max_labels; ++i)
    s += (i ? ", " : "") + std::to_string(h[i].first) + " (" + std::to_string(h[i].second) + ")";
  if (h.size() > max_labels) s += ", ... (" + std::to_string(h.size()) + " labels)";
  return s;
}

OrganImage prepare_organ_image(const LabelImage& input, const OrganSpec& spec, const RepairOptions& opt,
                               const std::string& name) {
  if (input.labels.size() != input.size() || input.size() == 0)
    throw std::invalid_argument("prepare_organ_image: the image's dimensions and labels disagree");
  // The request itself.
  if (spec.bulk_label == 0) throw OrganSpecError("--bulk-label 0 is the outside; choose a non-zero bulk label");
  for (std::int32_t l : spec.organ)
    if (l == 0) throw OrganSpecError("--organ 0: label 0 is the outside and cannot be part of the organ");
  std::vector<std::int32_t> out_labels;
  for (std::size_t s = 0; s < spec.inner.size(); ++s) {
    const auto& set = spec.inner[s];
    if (set.empty()) throw OrganSpecError("--inner needs at least one label");
    for (std::int32_t l : set) {
      if (l == 0) throw OrganSpecError("--inner 0: label 0 is the outside and cannot be an internal structure");
      for (std::size_t t = 0; t < s; ++t)
        if (std::find(spec.inner[t].begin(), spec.inner[t].end(), l) != spec.inner[t].end())
          throw OrganSpecError("label " + std::to_string(l) + " is in two --inner structures (" +
                               set_name(spec.inner[t]) + " and " + set_name(set) + ")");
    }
    out_labels.push_back(set.front());
    if (set.front() == spec.bulk_label)
      throw OrganSpecError("--bulk-label " + std::to_string(spec.bulk_label) + " collides with --inner " +
                           set_name(set) + " (an internal structure keeps its first image label, " +
                           std::to_string(set.front()) + "); choose another --bulk-label");
  }

  // Every requested label must have a voxel.
  const auto hist = histogram(input);
  const auto count_of = [&](std::int32_t l) -> std::size_t {
    const auto it = std::lower_bound(hist.begin(), hist.end(), std::make_pair(l, std::size_t(0)));
    return it != hist.end() && it->first == l ? it->second : 0;
  };
  const auto absent = [&](const std::string& option, std::int32_t l) {
    return OrganSpecError(option + ": label " + std::to_string(l) + " has no voxel in " + name + " (labels present: " +
                          label_histogram_text(input) + ")");
  };
  for (std::int32_t l : spec.organ)
    if (!count_of(l)) throw absent("--organ " + set_name(spec.organ), l);
  for (const auto& set : spec.inner)
    for (std::int32_t l : set)
      if (!count_of(l)) throw absent("--inner " + set_name(set), l);

  // Input label -> output label.
  std::unordered_map<std::int32_t, std::int32_t> relabel;
  for (const auto& [l, n] : hist) {
    (void)n;
    std::int32_t out = 0;
    if (spec.organ.empty() ? l != 0 : std::find(spec.organ.begin(), spec.organ.end(), l) != spec.organ.end())
      out = spec.bulk_label;
    for (std::size_t s = 0; s < spec.inner.size(); ++s)
      if (std::find(spec.inner[s].begin(), spec.inner[s].end(), l) != spec.inner[s].end()) out = out_labels[s];
    relabel[l] = out;
  }
  std::vector<std::int32_t> dense;
  const bool small = !hist.empty() && hist.front().first >= 0 && hist.back().first < 65536;
  if (small) {
    dense.assign(static_cast<std::size_t>(hist.back().first) + 1, 0);
    for (const auto& kv : relabel) dense[static_cast<std::size_t>(kv.first)] = kv.second;
  }
  const auto map_label = [&](std::int32_t l) { return small ? dense[static_cast<std::size_t>(l)] : relabel.at(l); };

  OrganImage res;
  res.structure_labels = out_labels;
  // The bounding box of the selection.
  std::int64_t lo[3] = {input.nx, input.ny, input.nz}, hi[3] = {-1, -1, -1};
  for (std::int64_t k = 0; k < input.nz; ++k)
    for (std::int64_t j = 0; j < input.ny; ++j)
      for (std::int64_t i = 0; i < input.nx; ++i)
        if (map_label(input.at(i, j, k)) != 0) {
          const std::int64_t p[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
          }
        }
  if (hi[0] < 0) throw OrganSpecError("the organ is empty: " + name + " has no non-zero voxel");

  // Work on the box with room for the closing's ball and a background
  // margin (beyond the input everything is background).
  const double hmin = std::min({input.spacing[0], input.spacing[1], input.spacing[2]});
  const int max_r = !opt.repair ? 0 : opt.closing_radius >= 0 ? opt.closing_radius : std::max(0, opt.max_closing_radius);
  std::int64_t pad[3];
  for (int a = 0; a < 3; ++a)
    pad[a] = static_cast<std::int64_t>(std::ceil(max_r * hmin / input.spacing[static_cast<std::size_t>(a)] - 1e-9)) +
             std::max(opt.margin, 1) + 1;
  std::int64_t wd[3];
  for (int a = 0; a < 3; ++a) {
    wd[a] = hi[a] - lo[a] + 1 + 2 * pad[a];
    if (wd[a] > kMaxImageDim)
      throw OrganSpecError("the organ with its margin is " + std::to_string(wd[a]) +
                           " voxels long on an axis, more than 65535");
  }
  if (static_cast<std::uint64_t>(wd[0]) * static_cast<std::uint64_t>(wd[1]) * static_cast<std::uint64_t>(wd[2]) >
      0xffffffffu)
    throw OrganSpecError("the organ's box with its margin has more than 2^32 voxels; crop the image to the organ");
  std::array<double, 3> worigin;
  for (int a = 0; a < 3; ++a)
    worigin[static_cast<std::size_t>(a)] =
        input.origin[static_cast<std::size_t>(a)] +
        static_cast<double>(lo[a] - pad[a]) * input.spacing[static_cast<std::size_t>(a)];
  LabelImage w = make_label_image(wd[0], wd[1], wd[2], input.spacing, worigin);
  for (std::int64_t k = 0; k < input.nz; ++k) {
    const std::int64_t wk = k - lo[2] + pad[2];
    if (wk < 0 || wk >= wd[2]) continue;
    for (std::int64_t j = 0; j < input.ny; ++j) {
      const std::int64_t wj = j - lo[1] + pad[1];
      if (wj < 0 || wj >= wd[1]) continue;
      for (std::int64_t i = 0; i < input.nx; ++i) {
        const std::int64_t wi = i - lo[0] + pad[0];
        if (wi < 0 || wi >= wd[0]) continue;
        w.labels[w.index(wi, wj, wk)] = map_label(input.at(i, j, k));
      }
    }
  }
  const GridDims d{w.nx, w.ny, w.nz};
  for (std::int32_t l : w.labels) res.organ_input_voxels += l != 0;
  for (std::int32_t s : out_labels) {
    std::size_t n = 0;
    for (std::int32_t l : w.labels) n += l == s;
    res.input_voxels.push_back(n);
  }

  VoxelMask organ(w.labels.size());
  for (std::size_t v = 0; v < organ.size(); ++v) organ[v] = w.labels[v] != 0;
  res.organ_before = voxel_topology(organ, d);
  res.organ_after = res.organ_before;

  if (opt.repair) {
    const ComponentRepair cr = keep_largest_component(organ, d);
    if (cr.removed) {
      for (std::size_t v = 0; v < organ.size(); ++v)
        if (!organ[v]) w.labels[v] = 0;
      res.steps.push_back({"organ", "largest_component", 0, cr.removed, -1,
                           "organ: kept the largest of " + std::to_string(cr.components) + " components (" +
                               std::to_string(cr.kept) + " voxels), removed " + std::to_string(cr.removed) +
                               " voxels"});
    }
    const ClosingRepair cl = close_to_ball(organ, d, w.spacing, opt.max_closing_radius, nullptr, opt.closing_radius);
    for (std::size_t v = 0; v < organ.size(); ++v)
      if (organ[v] && w.labels[v] == 0) w.labels[v] = spec.bulk_label;
    if (cl.radius > 0)
      res.steps.push_back({"organ", "closing", cl.closed_voxels, 0, cl.radius,
                           "organ: closed with a ball of radius " + std::to_string(cl.radius) + " voxels (" +
                               mm_text(cl.radius_mm) + " mm), " +
                               std::to_string(cl.closed_voxels) + " voxels added to the bulk; tunnels " +
                               std::to_string(cl.before.tunnels()) + " -> " + std::to_string(cl.after.tunnels())});
    if (cl.filled_voxels)
      res.steps.push_back({"organ", "fill_cavities", cl.filled_voxels, 0, -1,
                           "organ: filled " + plural(cl.filled_cavities, "cavity", "cavities") + " (" +
                               std::to_string(cl.filled_voxels) + " voxels added to the bulk)"});
    res.organ_after = cl.after;

    for (std::size_t s = 0; s < out_labels.size(); ++s) {
      const std::int32_t lab = out_labels[s];
      const std::string target = "structure " + std::to_string(lab);
      VoxelMask m = mask_of(w, lab);
      if (std::find(m.begin(), m.end(), 1) == m.end())
        throw OrganDataError("structure " + set_name(spec.inner[s]) + ": none of its " +
                             std::to_string(res.input_voxels[s]) +
                             " voxels lies in the organ's largest component (try --organ with the labels around it)");
      const ComponentRepair sc = keep_largest_component(m, d);
      if (sc.removed) {
        for (std::size_t v = 0; v < m.size(); ++v)
          if (!m[v] && w.labels[v] == lab) w.labels[v] = spec.bulk_label;
        res.steps.push_back({target, "largest_component", 0, sc.removed, -1,
                             target + ": kept the largest of " + std::to_string(sc.components) + " components (" +
                                 std::to_string(sc.kept) + " voxels), " + std::to_string(sc.removed) +
                                 " voxels moved to the bulk"});
      }
      // The closing and the cavities, on the structure's box with room for
      // the ball (the same result as on the whole grid, much faster).
      Box b;
      label_box(w, lab, pad, b);
      VoxelMask sub = box_mask(w, b, lab);
      const VoxelMask fillable = box_mask(w, b, spec.bulk_label);
      const ClosingRepair c =
          close_to_ball(sub, b.dims(), w.spacing, opt.max_closing_radius, &fillable, opt.closing_radius);
      std::size_t sv = 0;
      for (std::int64_t k = b.lo[2]; k <= b.hi[2]; ++k)
        for (std::int64_t j = b.lo[1]; j <= b.hi[1]; ++j)
          for (std::int64_t i = b.lo[0]; i <= b.hi[0]; ++i)
            if (sub[sv++]) w.labels[w.index(i, j, k)] = lab;
      if (c.radius > 0)
        res.steps.push_back({target, "closing", c.closed_voxels, 0, c.radius,
                             target + ": closed with a ball of radius " + std::to_string(c.radius) + " voxels, " +
                                 std::to_string(c.closed_voxels) + " bulk voxels added; tunnels " +
                                 std::to_string(c.before.tunnels()) + " -> " + std::to_string(c.after.tunnels())});
      if (c.filled_voxels)
        res.steps.push_back({target, "fill_cavities", c.filled_voxels, 0, -1,
                             target + ": filled " + plural(c.filled_cavities, "cavity", "cavities") + " (" +
                                 std::to_string(c.filled_voxels) + " bulk voxels)"});
    }
  }

  res.contacts = contacts_of(w, out_labels);
  if (opt.detach_inner) {
    // Inner voxels with a 26-neighbour outside or in another structure go
    // to the bulk, so one layer of bulk separates the surfaces.
    std::vector<std::size_t> moved(out_labels.size(), 0);
    std::vector<std::size_t> to_bulk;
    for (std::size_t v = 0; v < w.labels.size(); ++v) {
      const std::int32_t l = w.labels[v];
      if (l == 0 || l == spec.bulk_label) continue;
      std::int64_t i, j, k;
      decode(d, v, i, j, k);
      bool touch = on_border(d, i, j, k);
      for_all_neighbours(d, i, j, k, [&](std::size_t u) {
        const std::int32_t m = w.labels[u];
        if (m == 0 || (m != l && m != spec.bulk_label)) touch = true;
      });
      if (touch) to_bulk.push_back(v);
    }
    for (std::size_t v : to_bulk) {
      const auto s = std::find(out_labels.begin(), out_labels.end(), w.labels[v]) - out_labels.begin();
      ++moved[static_cast<std::size_t>(s)];
      w.labels[v] = spec.bulk_label;
    }
    for (std::size_t s = 0; s < out_labels.size(); ++s) {
      if (!moved[s]) continue;
      const std::int32_t lab = out_labels[s];
      VoxelMask m = mask_of(w, lab);
      if (std::find(m.begin(), m.end(), 1) == m.end())
        throw OrganDataError("structure " + set_name(spec.inner[s]) +
                             ": --detach-inner removed all its voxels (it is at most two voxels thick)");
      const ComponentRepair sc = keep_largest_component(m, d);
      for (std::size_t v = 0; v < m.size(); ++v)
        if (!m[v] && w.labels[v] == lab) w.labels[v] = spec.bulk_label;
      res.steps.push_back({"structure " + std::to_string(lab), "detach", 0, moved[s] + sc.removed, -1,
                           "structure " + std::to_string(lab) + ": moved " + std::to_string(moved[s]) +
                               " voxels touching the outside or another structure to the bulk" +
                               (sc.removed ? " (and " + std::to_string(sc.removed) + " cut off by that)" : "")});
    }
    res.contacts = contacts_of(w, out_labels);
  }
  // (Detaching moves voxels within the organ: organ_after stands.)
  for (std::int32_t lab : out_labels) res.structures_after.push_back(label_topology(w, lab));

  // What still stands in the way, and what would fix it.
  if (!res.organ_after.is_ball())
    res.warnings.push_back("the organ has " + topology_text(res.organ_after) +
                           (opt.repair ? (opt.closing_radius >= 0
                                              ? " after the repairs: a larger --closing (now " +
                                                    std::to_string(opt.closing_radius) + ") may remove the tunnels"
                                              : " after the repairs: a larger --max-closing (now " +
                                                    std::to_string(opt.max_closing_radius) +
                                                    ") may remove the tunnels")
                                       : ": the repairs (without --no-repair) would keep the largest component, "
                                         "fill cavities and close tunnels"));
  for (std::size_t s = 0; s < out_labels.size(); ++s) {
    const std::string nm = "structure " + std::to_string(out_labels[s]);
    const StructureContacts& c = res.contacts[s];
    if (c.touching_outside)
      res.warnings.push_back(nm + " touches the outside of the organ at " + std::to_string(c.touching_outside) +
                             " voxels: --detach-inner moves them to the bulk");
    for (const auto& t : c.touching)
      if (t.first > out_labels[s])  // each pair once
        res.warnings.push_back(nm + " touches structure " + std::to_string(t.first) + " at " +
                               std::to_string(t.second) + " voxels: --detach-inner separates them");
    if (!res.structures_after[s].is_ball())
      res.warnings.push_back(nm + " has " + topology_text(res.structures_after[s]) +
                             (opt.repair ? "" : ": the repairs (without --no-repair) may fix it"));
  }

  // Crop to the organ plus the margin.
  std::int64_t clo[3] = {w.nx, w.ny, w.nz}, chi[3] = {-1, -1, -1};
  for (std::int64_t k = 0; k < w.nz; ++k)
    for (std::int64_t j = 0; j < w.ny; ++j)
      for (std::int64_t i = 0; i < w.nx; ++i)
        if (w.at(i, j, k) != 0) {
          const std::int64_t p[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            clo[a] = std::min(clo[a], p[a]);
            chi[a] = std::max(chi[a], p[a]);
          }
        }
  const std::int64_t margin = std::max(opt.margin, 1);
  std::int64_t o[3], n[3];
  for (int a = 0; a < 3; ++a) {
    o[a] = clo[a] - margin;  // the work box's pad is at least margin + 1
    n[a] = chi[a] - clo[a] + 1 + 2 * margin;
  }
  std::array<double, 3> corigin;
  for (int a = 0; a < 3; ++a)
    corigin[static_cast<std::size_t>(a)] =
        input.origin[static_cast<std::size_t>(a)] +
        static_cast<double>(lo[a] - pad[a] + o[a]) * input.spacing[static_cast<std::size_t>(a)];
  res.image = make_label_image(n[0], n[1], n[2], input.spacing, corigin);
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i)
        res.image.labels[res.image.index(i, j, k)] = w.at(i + o[0], j + o[1], k + o[2]);
  for (int a = 0; a < 3; ++a) res.offset[static_cast<std::size_t>(a)] = lo[a] - pad[a] + o[a];
  return res;
}

}  // namespace vsdm
