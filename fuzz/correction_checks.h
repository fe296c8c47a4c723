#pragma once
// Shared by the correction harnesses (fuzz_surface_correction,
// fuzz_correction_budget): the input bytes as small numbers, and the
// rational count of non-positive tets (GMP, tests/support/exact_oracle.h),
// independent of CGAL's filtered predicates.

#include <cstddef>
#include <cstdint>

#include "kernel/mesh/tet_mesh.h"
#include "tests/support/exact_oracle.h"

namespace vsdm::fuzz {

/// The fuzzer's bytes, read one at a time; missing bytes read as 0.
class Bytes {
 public:
  Bytes(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  std::uint8_t u8() { return pos_ < n_ ? p_[pos_++] : 0; }
  /// A signed amount in [-1, 1).
  double unit() { return (static_cast<int>(u8()) - 128) / 128.0; }
  bool done() const { return pos_ >= n_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_, pos_ = 0;
};

/// Tets whose rational orientation is not strictly positive.
inline std::size_t rational_non_positive(const TetMesh& m) {
  std::size_t n = 0;
  for (const Tet& q : m.tets)
    n += test::rational_orientation(m.points[q[0]], m.points[q[1]], m.points[q[2]], m.points[q[3]]) != Sign::Positive;
  return n;
}

}  // namespace vsdm::fuzz
