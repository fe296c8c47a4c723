#pragma once
// Star-shapedness and the kernel region of a vertex's link polyhedron
// (section 3.1 of the paper, Correction method 1; DESIGN "the exact layer").
//
// Each tet of the 1-ball of v gives the link face opposite v, oriented so
// that v lies in its open half-space exactly when the tet is positive
// (kernel/mesh/tet_mesh.h, kLinkFace). The kernel region K(v) is the
// intersection of those open half-spaces: the points where v may sit with
// every tet of its ball strictly positive.
//
// Outcomes are kept apart (KernelKind): a certified binary64 point strictly
// inside K; K has interior in exact arithmetic but no binary64 point tried
// lies in it (Thin); the closure of K is non-empty but flat (Flat); K is
// empty (Empty). A fast floating-point path (kernel_polytope.h) proposes
// points, exact orientation predicates accept or reject them, and only
// when they reject does an exact LP (exact_lp.h) decide.

#include <array>
#include <cstdint>
#include <vector>

#include "kernel/exact/sign.h"
#include "kernel/mesh/tet_mesh.h"
#include "kernel/mesh/topology.h"

namespace vsdm {

/// The open half-space {p : orientation(a, b, c, p) is Positive}.
struct HalfSpace3 {
  Point3 a, b, c;
};

/// An axis-aligned closed box, lo <= hi componentwise.
struct Box3 {
  Point3 lo, hi;
};

/// Within the box. With P = box intersected with the *closed* half-spaces:
enum class KernelKind {
  Interior,  ///< star-shaped: `point` is strictly inside every half-space (exact)
  Thin,      ///< some point is strictly inside every half-space, but no binary64 point tried is
  Flat,      ///< P is non-empty but no point is strictly inside every half-space
             ///< (P has no interior, or a link face is degenerate: its open half-space is empty)
  Empty,     ///< P is empty
};

const char* to_string(KernelKind k);

struct KernelResult {
  KernelKind kind = KernelKind::Empty;
  /// Interior only: a point certified strictly inside every half-space, the
  /// double-precision centroid of the kernel polytope when that one passes
  /// the exact test, otherwise another certified point.
  Point3 point{0, 0, 0};
  bool point_is_centroid = false;
  /// Approximate (binary64) centroid and volume of K intersected with the
  /// box, for information and as a move target; volume 0 when the fast
  /// path found nothing.
  Point3 centroid_approx{0, 0, 0};
  double volume_approx = 0.0;
  /// Whether K reaches the box: then K may be unbounded (an open link) and
  /// only its part inside the box was considered.
  bool touches_box = false;
  bool used_exact_lp = false;
  /// When the exact LP ran: its optimum, rounded to binary64, the point of
  /// the box that maximises the smallest (normalised) margin over the
  /// half-spaces. For an empty kernel it is the least-violating position, a
  /// proposal for repair heuristics (never certified by itself).
  Point3 lp_point{0, 0, 0};
};

/// Counters of how often each path ran (geogram-style statistics).
struct KernelStats {
  std::size_t calls = 0;
  std::size_t hint_accepted = 0;     ///< a caller's hint point was inside
  std::size_t fast_path = 0;         ///< the fast path's point was certified
  std::size_t approx_lp = 0;         ///< the binary64 maximin ran (find_kernel_point)
  std::size_t exact_lp = 0;          ///< the exact LP ran
  std::size_t interior = 0, thin = 0, flat = 0, empty = 0;
  std::size_t no_point = 0;          ///< find_kernel_point certified nothing (no exact decision made)
  std::size_t work = 0;              ///< work units (see kernel_work_units)
};

/// Sign of the worst half-space at p: Positive iff p is strictly inside all
/// (exact); Zero if on some boundary and inside the rest; Negative if
/// outside one. Positive for an empty list.
Sign min_side(const std::vector<HalfSpace3>& hs, const Point3& p);

/// The half-spaces of the link of v (one per tet of its 1-ball).
std::vector<HalfSpace3> link_halfspaces(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v);

/// The bounding box of the link vertices of v (where a closed link's
/// kernel lies), enlarged by `margin` times its size on each side.
Box3 link_box(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v, double margin = 0.25);

struct KernelOptions {
  /// Points to try first (e.g. the vertex's current position): the first one
  /// certified inside is returned when want_centroid is false.
  std::vector<Point3> hints;
  /// Also compute the kernel polytope and prefer its centroid as `point`.
  bool want_centroid = true;
};

/// Decides the kernel region of the half-spaces within the box. Never
/// throws for degenerate input (repeated or collinear points give
/// half-spaces that are empty: orientation is Zero everywhere).
/// std::invalid_argument for non-finite coordinates or an inverted box.
KernelResult analyze_kernel(const std::vector<HalfSpace3>& hs, const Box3& box, const KernelOptions& options = {},
                            KernelStats* stats = nullptr);

/// The work of a kernel search, in units that do not depend on the machine
/// (a unit is about 0.1 us of one core of the development machine, measured
/// on the links of jittered cubes; docs/untangle.md): one per exact
/// orientation test of a point against a half-space and per row of a
/// binary64 simplex iteration, kClipWorkPerPlane per half-space clipped
/// from the binary64 polytope, kExactLpWorkPerRow per row of an exact LP
/// (CGAL's QP solver over Gmpzf).
constexpr std::size_t kClipWorkPerPlane = 50;
constexpr std::size_t kExactLpWorkPerRow = 1000;

/// What find_kernel_point found.
struct KernelPoint {
  bool certified = false;        ///< `point` is strictly inside every half-space and in the box (exact)
  Point3 point{0, 0, 0};
  bool point_is_centroid = false;
  /// The binary64 maximin point (approx_maximin_point, or the exact LP's
  /// optimum when that ran): the least-violating position when nothing is
  /// certified. A proposal, never certified by itself.
  Point3 least_violating{0, 0, 0};
  double margin_approx = 0.0;    ///< its smallest distance to the planes (binary64)
  bool used_exact_lp = false;
  std::size_t work = 0;          ///< work units spent
};

/// A certified point of K within the box, float first (Correction methods 1
/// and 2, where a point matters and an exact decision does not): the hints,
/// the binary64 polytope's centroid and vertex average, then the binary64
/// maximin point; the exact LP runs only when that maximin margin is not
/// clearly negative (K may have interior no binary64 proposal hit), to find
/// a point to certify. Every point returned as certified passed exact
/// orientation tests; an uncertified result decides nothing about K (use
/// analyze_kernel for that). Same input checks as analyze_kernel.
KernelPoint find_kernel_point(const std::vector<HalfSpace3>& hs, const Box3& box, const KernelOptions& options = {},
                              KernelStats* stats = nullptr);

}  // namespace vsdm
