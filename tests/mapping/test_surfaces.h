#pragma once
// Generated surfaces for the mSDM tests: icospheres deformed into bumpy,
// bent (C-shaped, not star-shaped about any centre near their middle) and
// twisted genus-0 surfaces, all with outward triangles.

#include <cmath>

#include "mapping/target/icosphere.h"

namespace vsdm::test {

/// kind 0: bumpy; 1: bumpy, stretched and bent into a C; 2: as 1, twisted.
inline Icosphere bumpy_surface(int subdivisions, int kind) {
  Icosphere m = make_icosphere(subdivisions);
  for (Point3& p : m.points) {
    double x = p[0], y = p[1], z = p[2];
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
  return m;
}

}  // namespace vsdm::test

namespace vsdm::test {

/// A torus (genus 1): n x m grid of quads, each split in two, outward.
inline Icosphere torus_surface(int n, int m, double big = 2.0, double small = 0.6) {
  Icosphere t;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      t.points.push_back({(big + small * std::cos(v)) * std::cos(u), (big + small * std::cos(v)) * std::sin(u),
                          small * std::sin(v)});
    }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>(((i + n) % n) * m + (j + m) % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

}  // namespace vsdm::test
