#include "io/organ/phantom.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/image/label_image.h"

namespace vsdm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// splitmix64: a tiny, fully specified generator, so a seed gives the same
// phantom everywhere.
struct SplitMix {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// The radius of the outer surface, relative to the ellipsoid, along unit
// direction u (in the ellipsoid-normalised frame).
double relative_radius(const PhantomShape& s, const Point3& u) {
  double r = 1.0;
  for (const PhantomShape::Wave& w : s.folds) {
    const double t = u[0] * w.direction[0] + u[1] * w.direction[1] + u[2] * w.direction[2];
    r += w.amplitude * std::sin(w.frequency * t + w.phase);
  }
  // The interhemispheric fissure: a groove along x = 0 over the top, fading
  // out towards the base.
  const double g = std::exp(-(u[0] / s.fissure_width) * (u[0] / s.fissure_width));
  r -= s.fissure_depth * g * smoothstep(-0.35, 0.25, u[2]);
  return r;
}

}  // namespace

PhantomShape make_phantom_shape(std::uint64_t seed) {
  SplitMix rng{seed * 0x2545f4914f6cdd1dULL + 0x1234567ULL};
  PhantomShape s;
  for (double& a : s.semi_axes) a *= rng.uniform(0.96, 1.04);
  s.bottom_axis *= rng.uniform(0.96, 1.04);
  // Gyri: plane waves on the sphere. Their wavelengths (about 35-60 mm on
  // the surface) stay above the default mesh size, so even the coarsest
  // mesh follows the folds without pinching.
  const int n_folds = 14;
  for (int k = 0; k < n_folds; ++k) {
    const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2 * kPi);
    const double rho = std::sqrt(std::max(0.0, 1 - z * z));
    PhantomShape::Wave w;
    w.direction = {rho * std::cos(phi), rho * std::sin(phi), z};
    w.frequency = rng.uniform(7.0, 11.0);
    w.phase = rng.uniform(0.0, 2 * kPi);
    w.amplitude = rng.uniform(0.015, 0.025);
    s.folds.push_back(w);
  }
  const std::int32_t labels[2] = {kPhantomLeftPutamen, kPhantomRightPutamen};
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;  // left is -x (RAS)
    PhantomShape::Ellipsoid& e = s.putamina[static_cast<std::size_t>(side)];
    e.centre = {sign * rng.uniform(22.0, 26.0), rng.uniform(2.0, 6.0), rng.uniform(0.0, 4.0)};
    e.semi_axes = {rng.uniform(5.5, 6.5), rng.uniform(13.0, 15.0), rng.uniform(8.5, 9.5)};
    e.yaw = sign * rng.uniform(0.12, 0.22);  // front ends towards the midline
    e.label = labels[side];
  }
  return s;
}

std::int32_t phantom_label(const PhantomShape& s, const Point3& p) {
  for (const PhantomShape::Ellipsoid& e : s.putamina) {
    const double dx = p[0] - e.centre[0], dy = p[1] - e.centre[1], dz = p[2] - e.centre[2];
    const double c = std::cos(e.yaw), sn = std::sin(e.yaw);
    const double x = (c * dx + sn * dy) / e.semi_axes[0], y = (-sn * dx + c * dy) / e.semi_axes[1],
                 z = dz / e.semi_axes[2];
    if (x * x + y * y + z * z < 1) return e.label;
  }
  const double az = p[2] >= 0 ? s.semi_axes[2] : s.bottom_axis;
  const Point3 q{p[0] / s.semi_axes[0], p[1] / s.semi_axes[1], p[2] / az};
  const double rho = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  if (rho == 0) return kPhantomBulk;
  const Point3 u{q[0] / rho, q[1] / rho, q[2] / rho};
  return rho < relative_radius(s, u) ? kPhantomBulk : 0;
}

std::array<Point3, 2> phantom_box(const PhantomShape& s) {
  double amp = 0;
  for (const auto& w : s.folds) amp += w.amplitude;
  const double f = 1 + amp + 0.05;
  return {Point3{-s.semi_axes[0] * f, -s.semi_axes[1] * f, -s.bottom_axis * f},
          Point3{s.semi_axes[0] * f, s.semi_axes[1] * f, s.semi_axes[2] * f}};
}

double phantom_cell_size(std::size_t target_tets) {
  // (cell size in mm, tets) measured on the phantom of seed 1 with the
  // criteria of make_phantom (docs/organ_models.md); other seeds are within
  // about 10%. Log-log interpolation between them, the end segments
  // extended beyond.
  static constexpr double kMeasured[][2] = {{16, 3898},   {12, 5478},    {9, 9353},     {7, 17074},
                                            {5, 42314},   {3.5, 118635}, {2.5, 323071}, {1.8, 861983}};
  constexpr std::size_t kRows = sizeof kMeasured / sizeof kMeasured[0];
  const double n = static_cast<double>(std::max<std::size_t>(target_tets, 1));
  std::size_t i = 0;
  while (i + 2 < kRows && n > kMeasured[i + 1][1]) ++i;
  const double h0 = kMeasured[i][0], n0 = kMeasured[i][1], h1 = kMeasured[i + 1][0], n1 = kMeasured[i + 1][1];
  const double h = h0 * std::pow(n / n0, std::log(h1 / h0) / std::log(n1 / n0));
  return std::clamp(h, 0.8, 30.0);
}

TetMesh make_phantom(const PhantomOptions& options, PhantomInfo* info) {
  const PhantomShape shape = make_phantom_shape(options.seed);
  const double h = options.cell_size > 0 ? options.cell_size : phantom_cell_size(options.target_tets);
  MesherOptions mo;
  mo.seed = options.seed;
  mo.criteria.facet_size = h;
  mo.criteria.cell_size = h;
  mo.criteria.facet_distance = h / 8;
  mo.criteria.facet_angle = 30;
  mo.criteria.cell_radius_edge_ratio = 3;
  // The three surfaces never meet: refine until the surface complex is a
  // manifold, whatever the size.
  mo.manifold = true;

  // The seeding image: the same function sampled every 2 mm; its connected
  // components (bulk, each putamen) seed the triangulation.
  const std::array<Point3, 2> box = phantom_box(shape);
  const double step = 2.0;
  std::int64_t n[3];
  for (int a = 0; a < 3; ++a) n[a] = static_cast<std::int64_t>(std::ceil((box[1][a] - box[0][a]) / step)) + 1;
  LabelImage seeds = make_label_image(n[0], n[1], n[2], {step, step, step}, {box[0][0], box[0][1], box[0][2]});
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i)
        seeds.labels[seeds.index(i, j, k)] = phantom_label(shape, seeds.position(i, j, k));

  PhantomInfo pi;
  pi.criteria = mo.criteria;
  const LabelFunction f = [&shape](const Point3& p) { return phantom_label(shape, p); };
  TetMesh mesh = mesh_label_function(f, box, seeds, mo, &pi.stats);
  for (std::int32_t l : {kPhantomBulk, kPhantomLeftPutamen, kPhantomRightPutamen})
    if (std::find(mesh.labels.begin(), mesh.labels.end(), l) == mesh.labels.end())
      throw std::runtime_error("phantom: label " + std::to_string(l) + " is missing from the mesh (cell size " +
                               std::to_string(h) + " mm)");
  if (info) *info = pi;
  return mesh;
}

}  // namespace vsdm
