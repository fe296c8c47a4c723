#pragma once
// The small jittered Kuhn cube that the repair harnesses build from their
// bytes, and where they put it: scaled by a power of two (exact) and moved
// by an offset, so that far from the origin coordinates have few bits to
// spare and a rounded split point lies off its edge.

#include <cmath>

#include "fuzz/fuzz_bytes.h"
#include "kernel/generate/cube_mesh.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm::fuzz {

/// Four bytes: 2-4 cells a side, a jitter below half a cell, a 16-bit seed.
inline CubeMeshOptions read_small_cube(Bytes& b) {
  CubeMeshOptions o;
  o.n = 2 + b.u8() % 3;
  o.jitter = (b.u8() % 64) / 128.0;
  o.seed = b.u8() | (b.u8() << 8);
  return o;
}

struct Placement {
  int scale_exp = 0;
  double offset = 0.0;
};

/// Two bytes: the exponent in [-max_exp, max_exp], the offset among the
/// first `offsets` (at most 5) of 0, 1, 1e6, 1e12, 1e15.
inline Placement read_placement(Bytes& b, int max_exp, int offsets) {
  static const double kOffsets[] = {0.0, 1.0, 1e6, 1e12, 1e15};
  Placement p;
  p.scale_exp = static_cast<int>(b.u8() % (2 * max_exp + 1)) - max_exp;
  p.offset = kOffsets[b.u8() % offsets];
  return p;
}

inline void place(TetMesh& m, const Placement& p) {
  for (Point3& q : m.points)
    for (double& x : q) x = std::ldexp(x, p.scale_exp) + p.offset;
}

}  // namespace vsdm::fuzz
