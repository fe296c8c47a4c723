// Times mSDM (mapping/surface/msdm.h, steps m1-m4) and the final certificate on a
// generated genus-0 surface of paper scale: the surface of a cube split into
// n x n quads per side (6 n^2 + 2 vertices; n = 96 gives 55,298), pushed onto
// the unit sphere, made bumpy, stretched and bent into a C (not star-shaped
// about its centre), then mapped onto a sphere and onto an elongated rotated
// ellipsoid. Seconds per stage, the folded faces after each stage (exact) and
// the distortion figures.
//
//   bench_msdm [n [kind]]   n quads per cube side (default 96),
//                           kind 0 bumpy, 1 bent, 2 bent and twisted (default)
//
// Exit code 1 when a map is not certified, 2 on a bad argument.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mapping/target/ellipsoid_target.h"
#include "mapping/surface/msdm.h"
#include "mapping/target/sphere_target.h"
#include "mapping/certificate/surface_certificate.h"

namespace {

using vsdm::Point3;
using vsdm::Triangle;

// The cube [-1, 1]^3's surface, n x n quads per side, each split in two,
// triangles outward; shared edge vertices are merged.
void cube_sphere(int n, std::vector<Point3>& pts, std::vector<Triangle>& tris) {
  auto key = [n](int i, int j, int k) { return (static_cast<long>(i) * (n + 1) + j) * (n + 1) + k; };
  std::vector<std::int32_t> id(static_cast<std::size_t>((n + 1) * (n + 1) * (n + 1)), -1);
  auto vertex = [&](int i, int j, int k) {
    std::int32_t& v = id[static_cast<std::size_t>(key(i, j, k))];
    if (v < 0) {
      v = static_cast<std::int32_t>(pts.size());
      pts.push_back({2.0 * i / n - 1.0, 2.0 * j / n - 1.0, 2.0 * k / n - 1.0});
    }
    return v;
  };
  // For each of the 6 sides: the fixed axis, its value (0 or n), and two
  // in-plane axes ordered so that (u x v) points outwards.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto corner = [&](int da, int db) {
            int c[3];
            c[axis] = side * n;
            c[u] = a + da;
            c[w] = b + db;
            return vertex(c[0], c[1], c[2]);
          };
          const std::int32_t p00 = corner(0, 0), p10 = corner(1, 0), p11 = corner(1, 1), p01 = corner(0, 1);
          if (side == 1) {
            tris.push_back({p00, p10, p11});
            tris.push_back({p00, p11, p01});
          } else {
            tris.push_back({p00, p11, p10});
            tris.push_back({p00, p01, p11});
          }
        }
    }
}

void deform(std::vector<Point3>& pts, int kind) {
  for (Point3& p : pts) {
    const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    double x = p[0] / l, y = p[1] / l, z = p[2] / l;
    const double r = 1.0 + 0.22 * std::sin(5 * x + 1) * std::sin(4 * y) * std::sin(3 * z + 0.5) +
                     0.1 * std::cos(7 * y + 2 * z);
    x *= r;
    y *= r;
    z *= r;
    if (kind >= 1) {
      x *= 3.0;
      z *= 0.8;
      const double bend = 1.3, th = x / bend;
      const double nx = (bend - z) * std::sin(th), nz = bend - (bend - z) * std::cos(th);
      x = nx;
      z = nz;
    }
    if (kind >= 2) {
      const double a = 0.6 * y;
      const double nx = x * std::cos(a) - z * std::sin(a), nz = x * std::sin(a) + z * std::cos(a);
      x = nx;
      z = nz;
    }
    p = {x, y, z};
  }
}

}  // namespace

int main(int argc, char** argv) {
  int n = 96, kind = 2;
  if (argc > 3 || (argc > 1 && (n = std::atoi(argv[1])) < 2) || (argc > 2 && ((kind = std::atoi(argv[2])) < 0 || kind > 2))) {
    std::fprintf(stderr, "usage: %s [n [kind]]   n >= 2, kind 0 bumpy, 1 bent, 2 bent and twisted\n", argv[0]);
    return 2;
  }
  std::vector<Point3> pts;
  std::vector<Triangle> tris;
  cube_sphere(n, pts, tris);
  deform(pts, kind);
  std::printf("surface: cube sphere n=%d, kind %d, %zu vertices, %zu triangles\n", n, kind, pts.size(), tris.size());

  const vsdm::SphereTarget sphere({0.1, -0.2, 0.3}, 2.0);
  const double c = std::cos(0.5), s = std::sin(0.5);
  const vsdm::EllipsoidTarget ellipsoid({1, 2, 3}, {3.0, 1.0, 0.6},
                                        vsdm::Matrix3{{{c, -s, 0}, {s * 0.8, c * 0.8, -0.6}, {s * 0.6, c * 0.6, 0.8}}});
  int status = 0;
  for (const vsdm::TargetSurface* target : {static_cast<const vsdm::TargetSurface*>(&sphere),
                                            static_cast<const vsdm::TargetSurface*>(&ellipsoid)}) {
    std::printf("\ntarget: %s\n", target->describe().c_str());
    const auto t0 = std::chrono::steady_clock::now();
    const vsdm::MsdmResult r = vsdm::run_msdm(pts, tris, *target, {}, vsdm::MsdmOptions{});
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double stages = 0.0;
    for (const vsdm::StageReport& st : r.stages) {
      stages += st.seconds;
      std::printf("  %-3s %7.2f s  %8zu %-15s folded %6zu  r_angle %5.1f%%  r_area %5.1f%%  mean angle error %5.2f deg\n",
                  st.name.c_str(), st.seconds, st.iterations,
                  st.name == "m1" ? "control points" : "sweeps", st.folds.folded(), st.distortion.r_angle,
                  st.distortion.r_area, st.distortion.mean_angle_error_deg);
    }
    const auto t1 = std::chrono::steady_clock::now();
    const vsdm::SurfaceCertificate cert = vsdm::certify_surface_map(r.points, tris, *target, r.reversed_orientation);
    const double cert_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    std::printf("  m1-m4 %.2f s (run_msdm %.2f s with its censuses), certificate %.3f s\n", stages, total, cert_s);
    std::printf("  %s\n", cert.verdict().c_str());
    if (!cert.certified()) status = 1;
  }
  return status;
}
