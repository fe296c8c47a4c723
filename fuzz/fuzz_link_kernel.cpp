// Differential harness of the kernel-region computation (kernel/link/link_kernel.h)
// against an independent exact oracle (tests/support/kernel_oracle.h: vertex
// enumeration in GMP rationals). Fuzzer bytes build small, often degenerate
// half-space sets: coplanar and repeated points, many planes through one
// point, reversed pairs (flat kernels), slabs a few ulps thick, huge and tiny
// magnitudes, hints on corners. Every claim is checked:
//   - a returned point must be strictly inside every half-space and in the box
//     (exactly, in rationals);
//   - Empty / Flat must be what the oracle says;
//   - Interior or Thin only where the oracle finds interior.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "kernel/link/link_kernel.h"
#include "tests/support/kernel_oracle.h"

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  std::uint8_t u8() { return i_ < n_ ? d_[i_++] : 0; }
  double raw() {
    std::uint64_t b = 0;
    for (int k = 0; k < 8; ++k) b = (b << 8) | u8();
    double x;
    std::memcpy(&x, &b, sizeof x);
    return std::isfinite(x) ? x : 0.0;
  }
  // A coordinate: small integers (exact planes), raw bit patterns, or
  // scaled values.
  double coord() {
    switch (u8() % 4) {
      case 0: return static_cast<double>(static_cast<int>(u8() % 9) - 4);
      case 1: return raw();
      case 2: return (static_cast<int>(u8()) - 128) * std::ldexp(1.0, static_cast<int>(u8() % 64) - 32);
      default: return (static_cast<int>(u8()) - 128) / 64.0;
    }
  }
  bool done() const { return i_ >= n_; }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t i_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const int m = 1 + in.u8() % 8;
  std::vector<vsdm::HalfSpace3> hs;
  for (int i = 0; i < m && !in.done(); ++i) {
    vsdm::HalfSpace3 h;
    const int mode = in.u8() % 6;
    for (vsdm::Point3* p : {&h.a, &h.b, &h.c})
      for (double& x : *p) x = in.coord();
    if (mode == 1 && !hs.empty()) h.a = hs[0].a;                     // planes through one point
    if (mode == 2 && !hs.empty()) h = {hs.back().a, hs.back().c, hs.back().b};  // reversed: flat
    if (mode == 3) h.c = h.b;                                         // degenerate face
    if (mode == 4 && !hs.empty()) {
      // A parallel plane a few ulps away, facing the other way: a thin slab.
      const vsdm::HalfSpace3& g = hs.back();
      const int ulps = in.u8() % 4;
      h = {g.a, g.c, g.b};
      for (vsdm::Point3* p : {&h.a, &h.b, &h.c})
        for (int k = 0; k < ulps; ++k) (*p)[0] = std::nextafter((*p)[0], INFINITY);
    }
    hs.push_back(h);
  }
  vsdm::Box3 box;
  for (int k = 0; k < 3; ++k) {
    double a = in.coord(), b = in.coord();
    if (a > b) std::swap(a, b);
    if (in.u8() % 2) a = -4, b = 4;
    box.lo[k] = a;
    box.hi[k] = b;
  }
  vsdm::KernelOptions opt;
  opt.want_centroid = in.u8() % 2;
  const int hints = in.u8() % 3;
  for (int i = 0; i < hints; ++i) opt.hints.push_back({in.coord(), in.coord(), in.coord()});
  if (in.u8() % 2) opt.hints.push_back(box.lo);  // a corner

  vsdm::KernelStats st;
  const vsdm::KernelResult r = vsdm::analyze_kernel(hs, box, opt, &st);
  const vsdm::KernelKind want = vsdm::test::oracle_kernel_kind(hs, box);
  if (want == vsdm::KernelKind::Interior) {
    if (r.kind != vsdm::KernelKind::Interior && r.kind != vsdm::KernelKind::Thin) __builtin_trap();
  } else if (r.kind != want) {
    __builtin_trap();
  }
  if (r.kind == vsdm::KernelKind::Interior) {
    if (!vsdm::test::oracle_strictly_inside(hs, r.point)) __builtin_trap();
    for (int k = 0; k < 3; ++k)
      if (!(r.point[k] >= box.lo[k] && r.point[k] <= box.hi[k])) __builtin_trap();
  }
  if (st.calls != 1) __builtin_trap();
  return 0;
}
