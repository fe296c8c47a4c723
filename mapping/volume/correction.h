#pragma once
// Correction method 1 of the paper (section 3.1, steps v3 and v7): remove
// inverted tets by moving vertices into the kernel regions of their link
// polyhedra.
//
//   for each free vertex v of a non-positive tet:
//     if the link of v is star-shaped (its kernel K(v) has interior):
//       move v into K(v), to its centroid when that is certified inside
//     else:
//       move each free vertex w of the link of v into K(w), then retry v
//     if v still has no kernel: move v to the least-violating position (the
//       exact LP's optimum) when that leaves fewer non-positive tets around v
//       (an extension: the paper stops at the link vertices)
//   when a round leaves as many non-positive tets as before: relax the free
//     vertices of growing neighbourhoods (1 to 3 rings) of each stuck tet
//     together, kept only if the neighbourhood gets better (extension)
//   repeat until no non-positive tet is left or nothing improves
//
// Kernel points come float first (kernel/link/link_kernel.h,
// find_kernel_point): binary64 proposals, accepted only by exact orientation
// tests; the exact LP runs only to certify a point where the binary64
// maximin says a kernel may have interior. Work is bounded
// (CorrectionBudget, in machine-independent units) and regions are bounded
// in rings and vertices; a run that spends its budget stops with what it
// has, which is never worse than its input (the count below is monotone).
//
// Every position taken is certified strictly inside the kernel by exact
// predicates, so every tet around a moved vertex is strictly positive after
// the move: the number of non-positive tets never rises (each move is also
// checked by an exact census of the touched tets, and undone if it made
// that census worse, which would be a bug). Fixed vertices never move.
// Connectivity never changes.
//
// Why here and not in kernel/: this is a mapping stage (it decides where
// vertices go, under a policy of fixed sets and rounds), built on the
// kernel's exact link geometry (kernel/link/link_kernel.h), which stays free of
// policy.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kernel/exact/census.h"
#include "kernel/link/link_kernel.h"
#include "kernel/mesh/tet_mesh.h"

namespace vsdm {

struct CorrectionProgress {
  std::size_t round = 0;
  std::size_t non_positive = 0;  ///< non-positive tets after the round (during it: now)
  std::size_t moves = 0;         ///< vertex moves in the round (so far)
  std::size_t work = 0;          ///< work units spent so far (of the budget)
  bool in_round = false;         ///< a heartbeat during a round, not its end
};

/// Why a run stopped.
enum class CorrectionStop {
  Done,         ///< no non-positive tet left (or none to begin with)
  NoMoves,      ///< a round moved nothing
  Patience,     ///< `patience` rounds without fewer non-positive tets
  MaxRounds,    ///< max_rounds reached
  WorkBudget,   ///< the work budget was spent
  TimeGuard,    ///< the wall-clock guard fired (a last resort: results then depend on the machine)
};
const char* to_string(CorrectionStop s);

/// The round limits of both methods: MaxRounds once `rounds` reaches
/// max_rounds, Patience once `stagnant` (rounds without fewer non-positive
/// tets) reaches patience; nothing while another round may run.
std::optional<CorrectionStop> round_limit(std::size_t rounds, std::size_t max_rounds, std::size_t stagnant,
                                          std::size_t patience);

/// Bounds on the work of one run. Work is counted in units that do not
/// depend on the machine (kernel/link/link_kernel.h: about 0.1 us each on
/// the development machine; one per tet orientation evaluated), so a run
/// stops at the same place on every machine; the wall clock is only a last
/// resort.
///
/// The budget grows while the run makes progress (issue 12: on a 515k-tet
/// head v7 spent a fixed 2e8 units in 3.6 s while the count of tets left was
/// still falling): when the run has spent `work` units and has fewer
/// non-positive tets than when it began, it gets another `stretch` units,
/// and so on while each stretch ends with fewer non-positive tets than it
/// began with, never beyond `max_work` in all. A stretch without progress,
/// or the cap, ends the run (CorrectionStop::WorkBudget).
struct CorrectionBudget {
  /// Units before the first check of progress (0: unbounded); the whole
  /// budget when max_work is not above it. About ten million per second
  /// of one core of the development machine (docs/untangle.md).
  std::size_t work = 0;
  /// Wall-clock guard in seconds (0: none). When it fires the run says so.
  double seconds = 0.0;
  /// A progress heartbeat (CorrectionProgress::in_round) every this many
  /// units inside a round (0: none): no long round is silent.
  std::size_t heartbeat = 20'000'000;  // about 2 s
  /// The cap of the growth: units for the whole run (at most `work` when
  /// not above it: no growth). Callers scale it with the mesh
  /// (VsdmOptions::correction_work_per_tet).
  std::size_t max_work = 0;
  /// Units granted per extension (0: `work`).
  std::size_t stretch = 0;
};

/// Work accounting against a CorrectionBudget, shared by methods 1 and 2:
/// the caller counts its work and asks spent() between steps, with the
/// count of non-positive tets it has now (the growth rule above).
class WorkMeter {
 public:
  explicit WorkMeter(const CorrectionBudget& budget);
  /// True once `work` reaches the budget (its current stretch spent
  /// without progress since the stretch began, or the cap reached) or the
  /// wall-clock guard fires (then stop() says which); otherwise calls
  /// `beat` (if any) every budget.heartbeat units. `bad`: the non-positive
  /// tets now (the first call's count is where the first stretch began).
  bool spent(std::size_t work, std::size_t bad, const std::function<void()>& beat = {});
  const std::optional<CorrectionStop>& stop() const { return stop_; }
  double seconds() const;
  /// Where the current stretch ends (0: unbounded), and the cap.
  std::size_t limit() const { return limit_; }
  std::size_t cap() const { return cap_; }
  /// Stretches granted beyond the first.
  std::size_t extensions() const { return extensions_; }

 private:
  CorrectionBudget budget_;
  std::chrono::steady_clock::time_point t0_;
  std::size_t checked_at_ = 0, beat_at_ = 0;
  std::size_t limit_ = 0, cap_ = 0, extensions_ = 0;
  std::size_t mark_ = SIZE_MAX;  // non-positive tets when the current stretch began (SIZE_MAX: not yet seen)
  std::optional<CorrectionStop> stop_;
};

struct CorrectionOptions {
  /// One entry per vertex: non-zero never moves. Required (the caller
  /// decides; vsdm untangle fixes the boundary by default).
  std::vector<std::uint8_t> fixed;
  std::size_t max_rounds = 200;
  /// Stop after this many rounds in a row without fewer non-positive tets.
  std::size_t patience = 20;
  /// Region rounds: a stuck tet's neighbourhood grows ring by ring up to
  /// this many rings and this many free vertices (the cost of a region is
  /// its size times its sweeps).
  std::size_t region_rings = 6;
  std::size_t max_region_vertices = 96;
  /// The largest share (0 to 1) of the work budget left that the region
  /// step of one round may spend (no effect without a work budget). The
  /// regions of a large stuck cluster can each cost millions of units and
  /// rarely pay; unshared, the first round's regions spent a whole v7
  /// budget (issue 12: the phantom with a pinch at a vertex, 25 tets left;
  /// with the share it certifies; docs/benchmarks.md), leaving nothing for
  /// the vertex moves of later rounds, which the region moves unlock, nor
  /// for method 2's surface moves. The next round's regions start at the
  /// seed where this one stopped.
  double region_share = 0.25;
  /// The tet id from which the first round's region step takes its seeds
  /// (a caller resuming an earlier run's CorrectionReport::region_resume).
  std::int32_t region_start = 0;
  CorrectionBudget budget;
  /// Called after every round and at every heartbeat (progress on long runs).
  std::function<void(const CorrectionProgress&)> progress;
};

/// A connected group (through shared vertices) of tets left non-positive.
struct StuckCluster {
  std::vector<std::int32_t> tets;
  std::size_t free_vertices = 0;       ///< free vertices among its tets
  std::size_t tets_all_fixed = 0;      ///< tets whose four vertices are fixed: method 1 cannot touch them
  std::size_t kernel_empty = 0, kernel_flat = 0, kernel_thin = 0;  ///< outcomes of its free vertices' kernels
  std::size_t kernel_unanalysed = 0;   ///< movable vertices not analysed (beyond the report's bound)
};

struct CorrectionReport {
  Census before, after;
  std::size_t rounds = 0;
  std::size_t vertex_moves = 0;      ///< a vertex of a non-positive tet moved into its kernel
  std::size_t neighbour_moves = 0;   ///< a link vertex moved into its kernel (v not star-shaped)
  std::size_t improving_moves = 0;   ///< least-violating moves (empty kernel, fewer bad tets around v)
  std::size_t region_moves = 0;      ///< neighbourhoods of stuck clusters relaxed together
  std::size_t region_attempts = 0;   ///< neighbourhoods tried (each ring of each region)
  /// The seed tet where the last region step stopped because its share of
  /// the budget was spent (seeds from there on untried), or -1 when it
  /// tried every seed; CorrectionOptions::region_start when no region step
  /// ran.
  std::int32_t region_resume = -1;
  std::size_t undone_moves = 0;      ///< certified moves the touched-tet census refused (expected 0)
  std::size_t cached_kernels = 0;    ///< kernel analyses skipped: link unchanged since a failure
  KernelStats kernel;
  std::size_t work = 0;              ///< work units spent (CorrectionBudget)
  std::size_t budget_extensions = 0; ///< stretches granted beyond the first (CorrectionBudget)
  std::size_t budget_cap = 0;        ///< the cap the budget could grow to (0: unbounded)
  CorrectionStop stop = CorrectionStop::Done;
  std::vector<StuckCluster> stuck;   ///< what is left, and why
  double seconds = 0.0;
  bool success() const { return after.all_positive(); }
};

/// The smallest binary64 signed volume of the tets of v's 1-ball: the
/// tie-breaker of both correction methods (approximate; never a decision).
double min_ball_volume_approx(const TetMesh& mesh, const MeshTopology& topo, std::int32_t v);

/// Groups non-positive tets (ascending ids) into clusters sharing a vertex,
/// and counts per cluster its free vertices (is_free), its tets with no
/// free vertex, and the kernel outcome of each of its movable vertices
/// (movable; every vertex counted once, exact decisions by analyze_kernel,
/// at most max_analysed of them: a report must not cost more than the run).
/// Shared by methods 1 and 2.
std::vector<StuckCluster> stuck_clusters(const TetMesh& mesh, const MeshTopology& topo,
                                         const std::vector<std::int32_t>& bad_tets,
                                         const std::function<bool(std::int32_t)>& is_free,
                                         const std::function<bool(std::int32_t)>& movable,
                                         KernelStats* stats = nullptr, std::size_t max_analysed = 400);

/// Runs Correction method 1 in place. std::invalid_argument when `fixed` has
/// the wrong size or an index is out of range (validate first).
CorrectionReport correct_inversions(TetMesh& mesh, const CorrectionOptions& options);

}  // namespace vsdm
