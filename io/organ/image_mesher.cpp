// The only translation unit that instantiates CGAL Mesh_3 (image_mesher.h).
// Both entry points use one domain type, Labeled_mesh_domain_3 over a
// type-erased label function, so Mesh_3 is instantiated once.
#include "io/organ/image_mesher.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/ImageIO.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_3/initialize_triangulation_from_labeled_image.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Random.h>
#include <CGAL/refine_mesh_3.h>

#include "kernel/repair/reorient.h"

namespace vsdm {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
using DomainFunction = std::function<int(const K::Point_3&)>;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// CGAL's seeding prints its progress on std::cout, which is the report's
// stream in the CLI: keep it, for the stats, and print nothing.
class CaptureCout {
 public:
  CaptureCout() : old_(std::cout.rdbuf(text_.rdbuf())) {}
  ~CaptureCout() { std::cout.rdbuf(old_); }
  CaptureCout(const CaptureCout&) = delete;
  CaptureCout& operator=(const CaptureCout&) = delete;
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::streambuf* old_;
};

void check_criteria(const MeshingCriteria& c) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (!positive(c.facet_size) || !positive(c.facet_distance) || !positive(c.cell_size))
    throw std::invalid_argument("meshing criteria: facet_size, facet_distance and cell_size must be positive");
  // Mesh_3 terminates for facet angles up to 30 degrees and radius-edge
  // ratios above 2 (its documentation).
  if (!(c.facet_angle > 0 && c.facet_angle <= 30))
    throw std::invalid_argument("meshing criteria: facet_angle must be in (0, 30] degrees");
  if (!(c.cell_radius_edge_ratio >= 2) || !std::isfinite(c.cell_radius_edge_ratio))
    throw std::invalid_argument("meshing criteria: cell_radius_edge_ratio must be at least 2");
}

// A CGAL image holding a copy of the labels (int32, native order). Its
// origin is a float in CGAL (the image is used only to find seeds, whose
// positions need not be exact).
CGAL::Image_3 to_cgal_image(const LabelImage& img) {
  if (img.nx < 1 || img.ny < 1 || img.nz < 1 || img.labels.size() != img.size())
    throw std::invalid_argument("mesher: the label image is empty or inconsistent");
  _image* im = _createImage(static_cast<std::size_t>(img.nx), static_cast<std::size_t>(img.ny),
                            static_cast<std::size_t>(img.nz), 1, img.spacing[0], img.spacing[1], img.spacing[2],
                            sizeof(std::int32_t), WK_FIXED, SGN_SIGNED);
  if (!im || !im->data) throw std::bad_alloc();
  std::memcpy(im->data, img.labels.data(), img.labels.size() * sizeof(std::int32_t));
  im->tx = static_cast<float>(img.origin[0]);
  im->ty = static_cast<float>(img.origin[1]);
  im->tz = static_cast<float>(img.origin[2]);
  return CGAL::Image_3(im);
}

// The number after "  " in CGAL's "  N components were found." line.
std::size_t components_found(const std::string& log) {
  const std::size_t at = log.find(" components were found");
  if (at == std::string::npos) return 0;
  std::size_t b = at;
  while (b > 0 && std::isdigit(static_cast<unsigned char>(log[b - 1]))) --b;
  return b < at ? static_cast<std::size_t>(std::stoull(log.substr(b, at - b))) : 0;
}

// Puts the mesh in a canonical order: vertices sorted by coordinates; each
// tet rotated by an even permutation (orientation kept) to start with its
// smallest vertex, then its smallest remaining; tets sorted.
void canonical_order(TetMesh& m) {
  std::vector<std::int32_t> order(m.points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return m.points[a] < m.points[b]; });
  std::vector<std::int32_t> rank(order.size());
  std::vector<Point3> pts(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    rank[static_cast<std::size_t>(order[i])] = static_cast<std::int32_t>(i);
    pts[i] = m.points[static_cast<std::size_t>(order[i])];
  }
  m.points.swap(pts);
  struct Item {
    Tet t;
    std::int32_t label;
  };
  std::vector<Item> items(m.tets.size());
  for (std::size_t i = 0; i < m.tets.size(); ++i) {
    Tet t;
    for (int c = 0; c < 4; ++c) t[c] = rank[static_cast<std::size_t>(m.tets[i][c])];
    const int p = static_cast<int>(std::min_element(t.begin(), t.end()) - t.begin());
    if (p != 0) {
      // Two transpositions: an even permutation.
      std::swap(t[0], t[p]);
      const int q = p == 1 ? 2 : 1, r = p == 3 ? 2 : 3;
      std::swap(t[q], t[r]);
    }
    while (t[1] > t[2] || t[1] > t[3]) {  // rotate (1 2 3): even
      const std::int32_t x = t[1];
      t[1] = t[2];
      t[2] = t[3];
      t[3] = x;
    }
    items[i] = {t, m.labels[i]};
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.t < b.t; });
  for (std::size_t i = 0; i < items.size(); ++i) {
    m.tets[i] = items[i].t;
    m.labels[i] = items[i].label;
  }
}

// A size per label: the default, or the smallest of the labels involved
// (a cell's subdomain; the two sides of a surface patch), times factor.
class LabelSizeField {
 public:
  LabelSizeField(double fallback, const std::vector<std::pair<std::int32_t, double>>& sizes, double factor)
      : fallback_(fallback), sizes_(sizes), factor_(factor) {}
  K::FT operator()(const K::Point_3&, int, const Tr::Vertex::Index& index) const {
    double s = fallback_;
    if (const int* sub = boost::get<int>(&index)) {
      s = std::min(s, of(*sub));
    } else if (const auto* patch = boost::get<std::pair<int, int>>(&index)) {
      s = std::min({s, of(patch->first), of(patch->second)});
    }
    return s;
  }

 private:
  double of(int label) const {
    for (const auto& ls : sizes_)
      if (ls.first == label) return ls.second * factor_;
    return fallback_;
  }
  double fallback_;
  std::vector<std::pair<std::int32_t, double>> sizes_;
  double factor_;
};

TetMesh run_mesher(const DomainFunction& fn, const CGAL::Bbox_3& box, const CGAL::Image_3& seed_image,
                   const MesherOptions& options, MesherStats* stats) {
  check_criteria(options.criteria);
  MesherStats st;
  // Every random choice CGAL makes here derives from the seed.
  CGAL::Random rng(static_cast<unsigned int>(options.seed ^ (options.seed >> 32)));
  CGAL::get_default_random() = CGAL::Random(rng.get_seed());
  const Domain domain(fn, box, options.relative_error_bound, CGAL::Null_subdomain_index(), &rng);

  namespace p = CGAL::parameters;
  const MeshingCriteria& c = options.criteria;
  for (const auto& ls : options.label_sizes)
    if (!(ls.second > 0) || !std::isfinite(ls.second))
      throw std::invalid_argument("meshing criteria: label sizes must be positive");
  const LabelSizeField facet_size(c.facet_size, options.label_sizes, 1.0);
  const LabelSizeField facet_distance(c.facet_distance, options.label_sizes, c.facet_distance / c.facet_size);
  const LabelSizeField cell_size(c.cell_size, options.label_sizes, c.cell_size / c.facet_size);
  const Criteria criteria(p::facet_angle = c.facet_angle, p::facet_size = facet_size,
                          p::facet_distance = facet_distance, p::cell_radius_edge_ratio = c.cell_radius_edge_ratio,
                          p::cell_size = cell_size);

  C3t3 c3t3;
  auto t0 = std::chrono::steady_clock::now();
  {
    CaptureCout capture;
    initialize_triangulation_from_labeled_image(c3t3, domain, seed_image, criteria, std::int32_t());
    st.seed_components = components_found(capture.text());
  }
  st.initial_points = c3t3.triangulation().number_of_vertices();
  st.init_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  CGAL::Mesh_error_code error = CGAL::CGAL_MESH_3_NO_ERROR;
  CGAL::refine_mesh_3(c3t3, domain, criteria, p::no_exude(), p::no_perturb(),
                      p::no_odt(), p::no_lloyd(), p::no_reset_c3t3(),
                      options.manifold ? p::manifold() : p::non_manifold(),
                      p::mesh_3_options(p::maximal_number_of_vertices = options.max_vertices,
                                        p::pointer_to_error_code = &error));
  st.refine_ms = ms_since(t0);
  st.vertex_limit_reached = error == CGAL::CGAL_MESH_3_MAXIMAL_NUMBER_OF_VERTICES_REACHED;

  t0 = std::chrono::steady_clock::now();
  const Tr& tr = c3t3.triangulation();
  st.triangulation_vertices = tr.number_of_vertices();
  st.complex_cells = c3t3.number_of_cells_in_complex();
  TetMesh mesh;
  mesh.tets.reserve(st.complex_cells);
  mesh.labels.reserve(st.complex_cells);
  std::unordered_map<const void*, std::int32_t> index;
  for (auto cit = c3t3.cells_in_complex_begin(); cit != c3t3.cells_in_complex_end(); ++cit) {
    Tet t;
    for (int i = 0; i < 4; ++i) {
      const Tr::Vertex_handle v = cit->vertex(i);
      const auto ins = index.emplace(&*v, static_cast<std::int32_t>(mesh.points.size()));
      if (ins.second) {
        const K::Point_3 q = tr.point(v).point();
        mesh.points.push_back({q.x(), q.y(), q.z()});
      }
      t[i] = ins.first->second;
    }
    mesh.tets.push_back(t);
    mesh.labels.push_back(static_cast<std::int32_t>(c3t3.subdomain_index(cit)));
  }
  canonical_order(mesh);
  // A triangulation's finite cells are positively oriented in CGAL's sense,
  // which is ours (kernel/exact/orientation.h); this makes sure, by the exact
  // predicate, rather than trusting it.
  if (!mesh.tets.empty()) st.reordered = reorient_consistently(mesh).reordered;
  st.extract_ms = ms_since(t0);
  if (stats) *stats = st;
  return mesh;
}

}  // namespace

TetMesh mesh_label_image(const LabelImage& image, const MesherOptions& options, MesherStats* stats) {
  const CGAL::Image_3 cimg = to_cgal_image(image);
  const std::array<double, 3> o = image.origin;
  // The labelled function of CGAL's image domains, with the origin kept in
  // doubles: the label of largest trilinear weight among the 8 samples
  // around p (0 beyond the samples).
  const DomainFunction fn = [cimg, o](const K::Point_3& p) {
    return cimg.labellized_trilinear_interpolation<std::int32_t, double, int>(p.x() - o[0], p.y() - o[1],
                                                                              p.z() - o[2], 0);
  };
  const CGAL::Bbox_3 box(o[0] - image.spacing[0], o[1] - image.spacing[1], o[2] - image.spacing[2],
                         o[0] + static_cast<double>(image.nx) * image.spacing[0],
                         o[1] + static_cast<double>(image.ny) * image.spacing[1],
                         o[2] + static_cast<double>(image.nz) * image.spacing[2]);
  return run_mesher(fn, box, cimg, options, stats);
}

TetMesh mesh_label_function(const LabelFunction& f, const std::array<Point3, 2>& box, const LabelImage& seeds,
                            const MesherOptions& options, MesherStats* stats) {
  if (!f) throw std::invalid_argument("mesh_label_function: no function");
  for (int a = 0; a < 3; ++a)
    if (!(box[0][a] < box[1][a])) throw std::invalid_argument("mesh_label_function: empty box");
  const CGAL::Image_3 cimg = to_cgal_image(seeds);
  const DomainFunction fn = [&f](const K::Point_3& p) { return static_cast<int>(f({p.x(), p.y(), p.z()})); };
  const CGAL::Bbox_3 b(box[0][0], box[0][1], box[0][2], box[1][0], box[1][1], box[1][2]);
  return run_mesher(fn, b, cimg, options, stats);
}

}  // namespace vsdm
