#include "mapping/pipeline/vsdm_pipeline.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>
#include <thread>

#include "kernel/exact/orientation.h"
#include "kernel/mesh/topology.h"
#include "kernel/mesh/validation.h"
#include "mapping/metrics/tet_quality.h"
#include "mapping/certificate/map_certificate.h"
#include "kernel/parallel/thread_pool.h"
#include "mapping/volume/jam_breaker.h"
#include "mapping/volume/preserving_map.h"
#include "mapping/volume/quality_optimization.h"
#include "mapping/volume/relaxation.h"
#include "mapping/volume/side_check.h"
#include "mapping/target/sphere_target.h"
#include "mapping/pipeline/surface_constraints.h"
#include "mapping/volume/surface_correction.h"

namespace vsdm {

Point3 Alignment::apply(const Point3& x) const {
  return {scale * (x[0] - from[0]) + to[0], scale * (x[1] - from[1]) + to[1], scale * (x[2] - from[2]) + to[2]};
}

EllipsoidTarget make_ellipsoid_target(const EllipsoidPose& pose) {
  // EllipsoidPose keeps the axes' directions as rows; EllipsoidTarget maps
  // local to world by R y, so its columns are those directions.
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r[k][i] = pose.rotation[i][k];
  return EllipsoidTarget(pose.centre, pose.axes, r);
}

std::unique_ptr<TargetSurface> make_outer_target(const VolumeTargetSpec& target) {
  if (target.sphere) return std::make_unique<SphereTarget>(target.outer.centre, target.outer.axes[0]);
  return std::make_unique<EllipsoidTarget>(make_ellipsoid_target(target.outer));
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU seconds of the process so far, all threads (with the wall clock, it
// shows how many cores a step kept busy).
double cpu_seconds() {
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

std::string fmt(double x, int digits = 3) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

std::string label_text(const std::vector<std::int32_t>& labels) {
  std::string s;
  for (const std::int32_t l : labels) s += (s.empty() ? "" : ", ") + std::to_string(l);
  return s;
}

class Pipeline {
 public:
  Pipeline(const TetMesh& model, const VolumeTargetSpec& spec, const VsdmOptions& options)
      : model_(model), spec_(spec), opt_(options) {}

  VsdmResult run();

 private:
  void progress(const std::string& step, double fraction, const std::string& text) const {
    if (opt_.progress) opt_.progress(step, fraction, text);
  }
  void check_input();
  void align();
  void stage_done(VsdmStage& st, Clock::time_point t0);
  MsdmResult map_surface(const std::string& step, const std::string& surface, const SubSurface& s,
                         const TargetSurface& target, const ConstrainedTets& ct, std::uint64_t seed,
                         unsigned threads) const;
  void v1();
  void relax(const std::string& name, const std::vector<std::uint8_t>& fixed);
  void side_check();
  void untangle();
  void correct(const std::string& name, bool with_inner, bool after_v8 = false);
  void final_corrections();
  // Non-positive tets the last stage left.
  std::size_t left() const { return r_.stages.back().census.zero + r_.stages.back().census.negative; }
  // Puts `points` back (a better state an earlier stage left) and records it as a stage entry.
  void keep(const std::string& name, std::vector<Point3> points, const std::string& title);
  std::size_t final_rounds_ = 0, before_final_ = 0;  // the final corrections' rounds, and the tets left before them
  // What one attempt of v5-v7 left that did not clear: v6's output, its end
  // state and its count, and its inner targets (for untangled_pass).
  struct Attempt {
    std::vector<Point3> after_v6, end;
    std::size_t bad = 0;
    std::vector<EllipsoidTarget> inner;
    std::vector<EllipsoidPose> poses;
  };
  std::vector<Attempt> attempts_;
  // What the untangled pass left, and what the map left before it (SIZE_MAX: it did not run).
  std::size_t untangled_left_ = SIZE_MAX, untangled_from_ = SIZE_MAX;
  std::string sharp_near(const std::vector<std::int32_t>& tets) const;
  VolumeDistortion preserve(const std::string& name, const std::vector<std::uint8_t>& fixed, std::size_t round = 0);
  void v5(std::size_t attempt);
  void inner_steps();
  std::size_t again(const std::vector<Point3>& from, const std::function<void()>& step, const std::string& without,
                    std::size_t bad);
  void untangled_pass();
  void v9();
  bool certifies_in_memory();
  void table();

  const TetMesh& model_;
  const VolumeTargetSpec& spec_;
  const VsdmOptions& opt_;
  VsdmResult r_;
  std::unique_ptr<ThreadPool> pool_;         // r_.threads threads: the census after every step
  double cpu_mark_ = 0;                      // process CPU seconds when the last step's censuses ended
  MeshTopology topo_;
  TetMesh aligned_;                          // the model after the similarity transform
  std::unique_ptr<TargetSurface> outer_;
  std::vector<EllipsoidTarget> inner_;
  std::vector<std::vector<Triangle>> ims_tris_;
  std::vector<Triangle> oms_tris_;
  std::vector<std::uint8_t> oms_, constrained_;  // OMS; OMS or IMS
  VertexClasses classes_;
  std::vector<std::vector<std::int32_t>> sharp_;  // per structure: its sharp surface vertices (validation)
};

void Pipeline::check_input() {
  // Labels that do not exist, before anything else (validation would also
  // say so, less directly).
  std::vector<std::int32_t> present(model_.labels.begin(), model_.labels.end());
  std::sort(present.begin(), present.end());
  present.erase(std::unique(present.begin(), present.end()), present.end());
  for (std::size_t k = 0; k < spec_.inner.size(); ++k) {
    if (spec_.inner[k].labels.empty()) throw VsdmInputError("inner target " + std::to_string(k) + " names no label");
    for (const std::int32_t l : spec_.inner[k].labels)
      if (!std::binary_search(present.begin(), present.end(), l))
        throw VsdmInputError("inner target " + std::to_string(k) + " names label " + std::to_string(l) +
                             ", which no tet of the model has (labels present: " + label_text(present) + ")");
  }
  ValidationOptions vo;
  for (const InnerTargetSpec& s : spec_.inner) vo.structures.push_back(s.labels);
  vo.threads = r_.threads;
  // The topology validation builds is the pipeline's (a mappable mesh has one).
  const MeshValidation val = validate_mesh(model_, vo, &topo_);
  if (!val.valid()) {
    std::string msg = "the model is not a valid tet mesh:";
    bool order_only = true;
    for (const ValidationIssue& i : val.issues)
      if (i.severity == Severity::Error) {
        msg += " " + i.message;
        order_only = order_only && i.code == "inconsistent_orientation";
      }
    if (order_only) msg += "; vsdm prepare makes the vertex order consistent";
    throw VsdmInputError(msg);
  }
  // Among the obstacles: a structure touching the outer surface or another
  // structure (the concurrent v5 relies on the latter).
  if (!val.mappable_to_ball()) {
    std::string msg = "the model cannot be mapped to a ball:";
    for (const std::string& o : val.obstacles) msg += " " + o + ";";
    msg.pop_back();
    // Obstacles of the structures alone (the outer surface is a ball) are
    // what vsdm prepare repairs, by relabelling.
    const bool outer_ok = val.tet_components == 1 && val.outer.is_sphere();
    bool structures_only = outer_ok;
    for (const StructureReport& s : val.structures) structures_only = structures_only && s.tets > 0;
    if (structures_only)
      msg += "; vsdm prepare repairs the structures' surfaces by relabelling the fewest tets";
    throw VsdmInputError(msg);
  }
  for (const StructureReport& s : val.structures) sharp_.push_back(s.sharp_ids);
  const Census c = exact_census(model_, *pool_);
  if (c.mirrored())
    throw VsdmInputError("every tet of the model is negative (exact predicates): its vertex order is mirrored; vsdm "
                         "prepare reorients it");
  if (!c.all_positive())
    throw VsdmInputError("the model has " + std::to_string(c.zero + c.negative) +
                         " non-positive tets (exact predicates); vSDM maps a positive mesh: run vsdm untangle first");
}

void Pipeline::stage_done(VsdmStage& st, Clock::time_point t0) {
  st.seconds = seconds_since(t0);
  st.cpu_seconds = cpu_seconds() - cpu_mark_;
  const auto t1 = Clock::now();
  st.census = exact_census(r_.mapped, *pool_);
  if (st.name != "align") {
    st.has_oms_folds = true;
    st.oms_folds = FoldTest(*outer_).census(r_.mapped.points, oms_tris_);
  }
  if (!inner_.empty() && ims_tris_.size() == inner_.size())
    for (std::size_t k = 0; k < inner_.size(); ++k)
      st.ims_folds.push_back(FoldTest(inner_[k]).census(r_.mapped.points, ims_tris_[k]));
  st.constrained_non_positive = ConstrainedTets(r_.mapped, topo_, constrained_).non_positive();
  const std::vector<double> q = mean_ratios(r_.mapped), rho = volume_share_ratios(aligned_, r_.mapped);
  st.min_mean_ratio = q.empty() ? 0.0 : *std::min_element(q.begin(), q.end());
  st.min_volume_share = rho.empty() ? 0.0 : *std::min_element(rho.begin(), rho.end());
  st.volume_share_below_floor = static_cast<std::size_t>(std::count_if(rho.begin(), rho.end(), [](double x) { return x < 0.01; }));
  st.census_seconds = seconds_since(t1);
  cpu_mark_ = cpu_seconds();
  progress(st.name, 1.0,
           std::to_string(st.census.zero + st.census.negative) + " non-positive tets, " + fmt(st.seconds) + " s");
  if (opt_.on_stage) opt_.on_stage(st, r_.mapped);
  r_.stages.push_back(std::move(st));
}

void Pipeline::align() {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = "align";
  st.title = "similarity transform into the outer target";
  Point3 c{0, 0, 0};
  std::size_t n = 0;
  for (std::size_t v = 0; v < oms_.size(); ++v)
    if (oms_[v]) {
      for (int k = 0; k < 3; ++k) c[k] += model_.points[v][k];
      ++n;
    }
  for (double& x : c) x /= static_cast<double>(n);
  // The scale that puts every model vertex at level `fill` or less of the
  // outer target, centred on its centre.
  EllipsoidPose unit = spec_.outer;
  if (spec_.sphere) unit.rotation = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  double worst = 0;
  for (const Point3& p : model_.points) {
    Point3 q{p[0] - c[0] + unit.centre[0], p[1] - c[1] + unit.centre[1], p[2] - c[2] + unit.centre[2]};
    worst = std::max(worst, unit.level(q));
  }
  r_.alignment.from = c;
  r_.alignment.to = spec_.outer.centre;
  r_.alignment.scale = opt_.fill / worst;
  for (Point3& p : r_.mapped.points) p = r_.alignment.apply(p);
  aligned_ = r_.mapped;
  st.notes.push_back("x -> " + fmt(r_.alignment.scale, 6) + " (x - " + point_text(c) + ") + " +
                     point_text(spec_.outer.centre) + ": the model fills " + fmt(opt_.fill) +
                     " of the outer target");
  for (std::size_t k = 0; k < spec_.inner.size(); ++k)
    if (!r_.chords.outer[k].empty() || r_.chords.four_ims_outside[k] > 0)
      st.notes.push_back("structure " + label_text(spec_.inner[k].labels) + " has " +
                         std::to_string(r_.chords.outer[k].size()) + " outer chords and " +
                         std::to_string(r_.chords.four_ims_outside[k]) +
                         " tets outside it with all four vertices on its surface: on a convex inner target they are "
                         "positive only in dents of the mapped surface, and no free vertex can fix the latter "
                         "(vsdm prepare removes both; mesh-image and phantom do by default)");
  if (r_.chords.no_free_vertex > 0)
    st.notes.push_back(std::to_string(r_.chords.no_free_vertex) + " tets (" + std::to_string(r_.chords.four_oms) +
                       " with four OMS vertices) have no free vertex: their signs are decided by the surface maps "
                       "alone (vsdm prepare gives each a free vertex)");
  stage_done(st, t0);
}

// `surface` names the surface in the progress lines (v5's IMS run concurrently).
MsdmResult Pipeline::map_surface(const std::string& step, const std::string& surface, const SubSurface& s,
                                 const TargetSurface& target, const ConstrainedTets& ct, std::uint64_t seed,
                                 unsigned threads) const {
  std::vector<Point3> pts;
  pts.reserve(s.global.size());
  for (const std::int32_t g : s.global) pts.push_back(r_.mapped.points[g]);
  MsdmConstraints cons;
  cons.validator = ct.validator(s);
  cons.validate_m2 = false;
  MsdmOptions mo = opt_.msdm;
  mo.seed = seed;
  mo.m4.threads = threads;
  mo.on_stage = [&](const StageReport& sr) {
    progress(step, -1, surface + " " + sr.name + " " + sr.title + ": " + std::to_string(sr.folds.folded()) +
                           " folded faces, " + fmt(sr.seconds) + " s");
  };
  return run_msdm(pts, s.triangles, target, cons, mo);
}

void Pipeline::v1() {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = "v1";
  st.title = "mSDM of the OMS onto the OTS";
  const SubSurface s = sub_surface(r_.mapped.points.size(), oms_tris_);
  const ConstrainedTets ct(r_.mapped, topo_, oms_);
  const MsdmResult m = map_surface("v1", "OMS", s, *outer_, ct, opt_.seed, r_.threads);
  for (std::size_t i = 0; i < s.global.size(); ++i) r_.mapped.points[s.global[i]] = m.points[i];
  st.msdm = m.stages;
  st.moves = s.global.size();
  if (!m.fold_free) st.notes.push_back("mSDM left folded faces: " + m.failure);
  stage_done(st, t0);
}

void Pipeline::relax(const std::string& name, const std::vector<std::uint8_t>& fixed) {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = name;
  st.title = name == "v2" ? "relaxation of the non-OMS vertices" : "relaxation of the inner vertices";
  progress(name, 0, "harmonic solve");
  RelaxationOptions ro;
  ro.threads = r_.threads;
  const RelaxationReport rr = relax_to_centroids(r_.mapped, topo_, fixed, ro);
  st.moves = rr.free_vertices;
  st.notes.push_back("fixed point of the centroid sweeps by a sparse solve (conjugate gradient, Eigen's incomplete "
                     "Cholesky, the three coordinates concurrently): " + std::to_string(rr.iterations) + " iterations, relative residual " +
                     fmt(rr.residual) + ", fixed-point error " + fmt(rr.fixed_point_error));
  stage_done(st, t0);
}

// v6's global untangling (untangle_free_vertices), a stage of its own named
// v6: every free vertex at once, the OMS and IMS fixed where v5 put them,
// each tet aiming at the aligned model's shape.
void Pipeline::untangle() {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = "v6";
  st.title = "global untangling of the inner vertices, OMS and IMS fixed";
  progress("v6", 0, "global untangling");
  UntangleOptions uo;
  uo.work = opt_.untangle_work_per_tet * r_.mapped.tets.size();
  // The work cap binds first: on brain_tetgen_q12 (665k tets) one thread
  // spent it in 177 s, past the correction's 120 s guard, which would make
  // the result depend on the machine.
  uo.seconds = 4 * opt_.correction_budget.seconds;
  uo.threads = r_.threads;
  const UntangleReport ur = untangle_free_vertices(r_.mapped, topo_, constrained_, aligned_, uo, [&](const UntangleProgress& p) {
    progress("v6", p.cap > 0 ? static_cast<double>(p.work) / static_cast<double>(p.cap) : 0.0,
             "global untangling: " + std::to_string(p.outer) + " eps updates, smallest det J " + fmt(p.detmin) + ", work " +
                 fmt(static_cast<double>(p.work) / 1e6) + " M units" +
                 (p.cap > 0 ? " (cap " + fmt(static_cast<double>(p.cap) / 1e6) + " M)" : std::string()));
  });
  st.moves = ur.kept ? ur.free_vertices : 0;
  st.notes.push_back(untangle_note(ur));
  stage_done(st, t0);
}

// v6's side check (mapping/volume/side_check.h), a stage of its own named v6:
// every IMS about its ellipsoid's centre, then the OMS about the outer
// target's.
void Pipeline::side_check() {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = "v6";
  st.title = "side check: free vertices on the wrong side of an IMS or the OMS moved across it";
  progress("v6", 0, "side check");
  std::vector<SideSurface> surfaces;
  for (std::size_t k = 0; k < inner_.size(); ++k) {
    SideSurface s;
    s.name = "IMS " + label_text(spec_.inner[k].labels);
    s.centre = inner_[k].centre();
    s.triangles = ims_tris_[k];
    s.labels = spec_.inner[k].labels;
    surfaces.push_back(std::move(s));
  }
  if (const std::optional<Point3> c = outer_->star_centre()) {
    SideSurface s;
    s.name = "OMS";
    s.centre = *c;
    s.triangles = oms_tris_;
    surfaces.push_back(std::move(s));
  }
  const SideCheckReport sr = put_on_their_side(r_.mapped, topo_, constrained_, surfaces);
  st.moves = sr.moved();
  st.notes.push_back(side_check_note(sr));
  stage_done(st, t0);
}

void Pipeline::correct(const std::string& name, bool with_inner, bool after_v8) {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = name;
  st.title = with_inner ? "Correction methods 1 and 2 (IMS along their ITS, OMS along the OTS)"
                        : "Correction method 1, and method 2 for OMS vertices along the OTS";
  if (after_v8) st.title += ", again from v8's output";
  std::vector<ConstrainedSurface> surfaces;
  surfaces.push_back({outer_.get(), oms_tris_});
  SurfaceCorrectionOptions so;
  so.surface_of.assign(r_.mapped.points.size(), -1);
  for (std::size_t v = 0; v < oms_.size(); ++v)
    if (oms_[v]) so.surface_of[v] = 0;
  if (with_inner)
    for (std::size_t k = 0; k < inner_.size(); ++k) {
      surfaces.push_back({&inner_[k], ims_tris_[k]});
      for (const Triangle& t : ims_tris_[k])
        for (const std::int32_t v : t) so.surface_of[v] = static_cast<std::int32_t>(k + 1);
    }
  so.budget = opt_.correction_budget;
  if (so.budget.work > 0)
    so.budget.max_work = so.budget.work + opt_.correction_work_per_tet * r_.mapped.tets.size();
  const double budget = static_cast<double>(so.budget.work), cap = static_cast<double>(so.budget.max_work);
  const SurfaceFloor floor(aligned_, r_.mapped, surfaces, opt_.msdm.m4);
  so.validator = [&](std::int32_t v, const Point3& p, const std::vector<Point3>& x) { return floor.accepts(v, p, x); };
  so.progress = [&](const SurfaceCorrectionProgress& p) {
    std::string text = "round " + std::to_string(p.round) + (p.jam ? " (jam breaker)" : p.in_round ? (p.method1 ? " (method 1)" : " (method 2)") : "") +
                       ": " + std::to_string(p.non_positive) + " non-positive";
    if (budget > 0)
      text += ", work " + fmt(static_cast<double>(p.work) / 1e6, 3) + " M units (stretch " + fmt(budget / 1e6) +
              " M, cap " + fmt(cap / 1e6) + " M)";
    progress(name, budget > 0 ? std::min(1.0, static_cast<double>(p.work) / cap) * 0.999 : -1, text);
  };
  // What one run did, in the stage's notes (`how`: the strategy).
  const auto describe = [&](const SurfaceCorrectionReport& cr, const SurfaceCorrectionOptions& o, const std::string& how) {
    const double stretch = static_cast<double>(o.budget.work), top = static_cast<double>(o.budget.max_work);
    st.moves += cr.surface_moves + cr.method1_moves;
    st.notes.push_back(how + std::to_string(cr.before.zero + cr.before.negative) + " -> " +
                       std::to_string(cr.after.zero + cr.after.negative) + " non-positive tets in " +
                       std::to_string(cr.rounds) + " rounds: " + std::to_string(cr.method1_moves) +
                       " method-1 moves, " + std::to_string(cr.surface_moves) + " surface moves (method 2); work " +
                       fmt(static_cast<double>(cr.work) / 1e6) + " M units, stopped: " + to_string(cr.stop));
    if (cr.jam.ran) st.notes.push_back(how + jam_note(cr.jam));
    if (cr.budget_extensions > 0)
      st.notes.push_back("the work budget grew " + std::to_string(cr.budget_extensions) + " times (stretches of " +
                         fmt(stretch / 1e6) + " M units, each granted because the last one lowered the count; cap " +
                         fmt(top / 1e6) + " M units)");
    if (cr.stop == CorrectionStop::WorkBudget || cr.stop == CorrectionStop::TimeGuard)
      st.notes.push_back(std::string(cr.stop == CorrectionStop::WorkBudget ? "the work budget (" : "the wall-clock guard (") +
                         (cr.stop == CorrectionStop::WorkBudget
                              ? fmt(static_cast<double>(cr.work) / 1e6) + " M units spent: " +
                                    (cr.work >= o.budget.max_work ? "the cap" : "a stretch without fewer non-positive tets")
                              : fmt(o.budget.seconds) + " s") +
                         ") ran out: the step hands on its best state, " +
                         std::to_string(cr.after.zero + cr.after.negative) + " non-positive tets");
  };
  const std::vector<Point3> input = r_.mapped.points;
  SurfaceCorrectionReport cr = correct_with_surfaces(r_.mapped, topo_, surfaces, so);
  describe(cr, so, "");
  // Another strategy from the same input when a few tets are left (issue
  // 12: which path the run takes decides whether a few tets stay; a
  // 40k-tet phantom certified with each round's method-1 regions unshared,
  // and is left with 18 with the share that lets a phantom pinched at a
  // vertex certify): the regions unshared, a fresh budget by the same rule;
  // the run with fewer non-positive tets is kept (both are monotone, so
  // neither is worse than the input). Bounded: one more run, only when at
  // most correction_retry_max_left tets are left.
  const std::size_t left = cr.after.zero + cr.after.negative;
  if (left > 0 && left <= opt_.correction_retry_max_left) {
    const std::vector<Point3> first = r_.mapped.points;
    r_.mapped.points = input;
    SurfaceCorrectionOptions ro = so;
    ro.method1_region_share = 1.0;
    ro.jam.max_left = 0;  // the jam breaker ran after the first run (its cost once, not twice)
    const SurfaceCorrectionReport rr = correct_with_surfaces(r_.mapped, topo_, surfaces, ro);
    describe(rr, ro, "again from the step's input, method 1's regions unshared: ");
    if (rr.after.zero + rr.after.negative < left) {
      cr = rr;
      st.moves = rr.surface_moves + rr.method1_moves;
      st.notes.push_back("kept: the second run (" + std::to_string(rr.after.zero + rr.after.negative) + " left)");
    } else {
      r_.mapped.points = first;
      st.moves -= rr.surface_moves + rr.method1_moves;
      st.notes.push_back("kept: the first run (" + std::to_string(left) + " left)");
    }
  }
  for (const StuckCluster& c : cr.stuck)
    st.notes.push_back("left: " + std::to_string(c.tets.size()) + " tets (first " + std::to_string(c.tets[0]) + "), " +
                       std::to_string(c.free_vertices) + " free vertices, " + std::to_string(c.tets_all_fixed) +
                       " with four constrained vertices" + sharp_near(c.tets));
  stage_done(st, t0);
}

// Where a cluster of tets left lies at sharp tips of a structure (the
// warning of validation): its tets' vertices and their neighbours, against
// each structure's sharp vertices. On brain_tetgen_q12 and _a2 (TetGen) the
// tets left are at the tips of putamen 51; a user reading the note knows
// where to look (vsdm check names them; prepare takes tets there out of the
// structure unless --keep-tips).
std::string Pipeline::sharp_near(const std::vector<std::int32_t>& tets) const {
  std::vector<std::uint8_t> near(r_.mapped.points.size(), 0);
  for (const std::int32_t t : tets)
    for (const std::int32_t v : r_.mapped.tets[t])
      for (const std::int32_t u : topo_.one_ball(v))
        for (const std::int32_t w : r_.mapped.tets[u]) near[w] = 1;
  std::string text;
  for (std::size_t k = 0; k < sharp_.size(); ++k) {
    std::string ids;
    std::size_t n = 0;
    for (const std::int32_t v : sharp_[k])
      if (near[v]) ids += (n++ ? ", " : "") + std::to_string(v);
    if (n)
      text += "; next to " + std::to_string(n) + " sharp " + (n == 1 ? "vertex" : "vertices") + " of structure " +
              label_text(spec_.inner[k].labels) + " (" + ids + ")";
  }
  return text;
}

VolumeDistortion Pipeline::preserve(const std::string& name, const std::vector<std::uint8_t>& fixed, std::size_t round) {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = name;
  st.title = name == "v4" ? "angle- and volume-preserving mapping, OMS fixed"
                          : "angle- and volume-preserving mapping, OMS and IMS fixed";
  const VolumeDistortion before = volume_distortion(aligned_, r_.mapped, r_.threads);
  PreservingOptions po;
  po.mu_v = opt_.mu_v;
  po.fixed = fixed;
  // Each round of the final corrections visits the free vertices in another seeded order.
  po.seed = opt_.seed + (name == "v4" ? 4 : 8) + 16 * round;
  if (round > 0) st.title += " (again, after the correction of round " + std::to_string(round) + ", another vertex order)";
  po.max_sweeps = opt_.preserving_sweeps;
  po.threads = r_.threads;
  po.search = opt_.preserving_search;
  po.progress = [&](std::size_t sweep, std::size_t moves, double energy) {
    progress(name, static_cast<double>(sweep) / static_cast<double>(po.max_sweeps),
             "sweep " + std::to_string(sweep) + ": " + std::to_string(moves) + " moves, E_v " + fmt(energy, 6));
  };
  const PreservingReport pr = preserve_angles_volumes(r_.mapped, aligned_, topo_, po);
  const VolumeDistortion after = volume_distortion(aligned_, r_.mapped, r_.threads);
  st.moves = pr.moves;
  st.energy_before = pr.energy_before;
  st.energy_after = pr.energy_after;
  st.notes.push_back(std::to_string(pr.sweeps) + " sweeps, " + std::to_string(pr.moves) + " moves of " +
                     std::to_string(pr.trials) + " trials (" + std::to_string(pr.refused) +
                     " refused by the exact test; " + std::to_string(pr.exact_calls) +
                     " orientations past the filter), " + std::to_string(pr.colours) + " colours on " +
                     std::to_string(pr.threads) + " threads, psi_v " + fmt(pr.psi_v) +
                     ", E_v " + fmt(pr.energy_before, 6) + " -> " + fmt(pr.energy_after, 6) +
                     (pr.converged ? "" : " (sweep limit reached)"));
  st.notes.push_back("r_angle " + fmt(before.r_angle) + " -> " + fmt(after.r_angle) + " %, r_vol " +
                     fmt(before.r_vol) + " -> " + fmt(after.r_vol) + " %");
  stage_done(st, t0);
  if (name == "v8") {
    r_.table.before_v8 = before;
    r_.table.after_v8 = after;
  }
  return after;
}

void Pipeline::v5(std::size_t attempt) {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = "v5";
  st.title = "inner targets and mSDM of each IMS onto its ITS";
  if (attempt > 0)
    st.title += " (attempt " + std::to_string(attempt + 1) + ", seeds + " + std::to_string(1000 * attempt) + ")";
  inner_.clear();
  const std::size_t n = spec_.inner.size();
  std::vector<EllipsoidPose> poses(n);
  std::vector<std::uint8_t> frozen(n, 0);
  std::vector<std::vector<std::int32_t>> ims_vertices(n);  // for the shell fit
  std::vector<std::vector<Point3>> ims_points(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!spec_.inner[k].automatic) {
      poses[k] = spec_.inner[k].pose;
      frozen[k] = 1;
      continue;
    }
    std::vector<Point3> pts;
    std::vector<std::uint8_t> seen(r_.mapped.points.size(), 0);
    for (const Triangle& t : ims_tris_[k])
      for (const std::int32_t v : t)
        if (!seen[v]) {
          seen[v] = 1;
          pts.push_back(r_.mapped.points[v]);
          ims_vertices[k].push_back(v);
        }
    poses[k] = fit_ellipsoid_pca(pts);
    st.notes.push_back("LT " + std::to_string(k) + " (labels " + label_text(spec_.inner[k].labels) +
                       "): PCA of " + std::to_string(pts.size()) + " IMS vertices, centre " +
                       point_text(poses[k].centre) + ", semi-axes " + fmt(poses[k].axes[0]) + ", " +
                       fmt(poses[k].axes[1]) + ", " + fmt(poses[k].axes[2]));
    ims_points[k] = std::move(pts);
  }
  EllipsoidPose outer = spec_.outer;
  if (spec_.sphere) outer.rotation = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  const PlacementReport pl = place_inner_targets(poses, outer, opt_.inner_margin, frozen);
  for (const std::string& s : pl.notes) st.notes.push_back(s);
  r_.placement_notes = pl.notes;
  if (!pl.ok) throw VsdmInputError("the inner targets do not fit: " + (pl.notes.empty() ? std::string() : pl.notes.back()));
  if (opt_.inner_shell_fit && n > 0) {
    // The model's shell (issue 13): each IMS vertex's distance to the
    // model's outer surface, and each structure's share of the volume.
    std::vector<ShellRoom> shell(n);
    for (std::size_t k = 0; k < n; ++k)
      if (!frozen[k])
        shell[k] = model_shell_room(aligned_, oms_tris_, ims_vertices[k], spec_.inner[k].labels, ims_points[k]);
    const PlacementReport fit = fit_inner_targets_to_shell(poses, outer, shell, opt_.inner_margin, frozen);
    for (const std::string& s : fit.notes) st.notes.push_back(s);
    r_.placement_notes.insert(r_.placement_notes.end(), fit.notes.begin(), fit.notes.end());
  }
  r_.inner_targets = poses;
  for (const EllipsoidPose& p : poses) inner_.push_back(make_ellipsoid_target(p));

  // mSDM of each IMS, "several IMSs at once": the runs are independent (the
  // structures share no vertex, the OMS is fixed), so they may run
  // concurrently; positions are written back after all have finished.
  std::vector<SubSurface> subs;
  for (std::size_t k = 0; k < n; ++k) subs.push_back(sub_surface(r_.mapped.points.size(), ims_tris_[k]));
  const ConstrainedTets ct(r_.mapped, topo_, constrained_);
  std::vector<MsdmResult> results(n);
  std::vector<std::string> errors(n);
  // The runs share the threads (m4 of each on its share; the results do not
  // depend on it).
  const unsigned per_run = std::max(1u, r_.threads / static_cast<unsigned>(std::max<std::size_t>(1, n)));
  auto run_one = [&](std::size_t k) {
    try {
      const std::string name = "IMS of LT " + std::to_string(k) + " (labels " + label_text(spec_.inner[k].labels) + ")";
      results[k] = map_surface("v5", name, subs[k], inner_[k], ct, opt_.seed + 5 + k + 1000 * attempt, per_run);
    } catch (const std::exception& e) {
      errors[k] = e.what();
    }
  };
  const unsigned threads = r_.threads;
  if (threads <= 1 || n <= 1) {
    for (std::size_t k = 0; k < n; ++k) run_one(k);
  } else {
    std::size_t next = 0;
    while (next < n) {
      std::vector<std::thread> pool;
      for (unsigned i = 0; i < threads && next < n; ++i) pool.emplace_back(run_one, next++);
      for (std::thread& t : pool) t.join();
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!errors[k].empty()) throw VsdmInputError("structure " + label_text(spec_.inner[k].labels) + ": " + errors[k]);
    for (std::size_t i = 0; i < subs[k].global.size(); ++i) r_.mapped.points[subs[k].global[i]] = results[k].points[i];
    for (const StageReport& sr : results[k].stages) st.msdm.push_back(sr);
    st.moves += subs[k].global.size();
    if (!results[k].fold_free)
      st.notes.push_back("mSDM of structure " + label_text(spec_.inner[k].labels) + " left folded faces: " +
                         results[k].failure);
  }
  stage_done(st, t0);
}

void Pipeline::keep(const std::string& name, std::vector<Point3> points, const std::string& title) {
  const auto t0 = Clock::now();
  r_.mapped.points = std::move(points);
  VsdmStage st;
  st.name = name;
  st.title = title;
  stage_done(st, t0);
}

// v7 again from `from` (v6's output) after `step` (a v6 of its own), with
// `bad` tets left by the state in memory: keeps the run that leaves fewer
// (a v7 entry restores the other when it is no better) and returns what is
// left.
std::size_t Pipeline::again(const std::vector<Point3>& from, const std::function<void()>& step,
                            const std::string& without, std::size_t bad) {
  std::vector<Point3> before = r_.mapped.points;
  r_.mapped.points = from;
  step();
  correct("v7", true);
  const std::size_t with = left();
  if (with < bad) return with;
  keep("v7", std::move(before), "kept: v7 " + without + " (" + std::to_string(bad) + " non-positive tets, " +
                                    std::to_string(with) + " with it)");
  return bad;
}

// Steps v5-v7, attempted again from the state after v4 with other mSDM
// seeds while v7 leaves non-positive tets (a jam of free vertices that
// Correction method 1 cannot undo one vertex at a time depends on where
// mSDM put the IMS vertices); the best attempt is kept. Each attempt's v6
// output and end state are kept for the global untangling (untangled_pass).
void Pipeline::inner_steps() {
  const std::vector<Point3> after_v4 = r_.mapped.points;
  std::size_t best = SIZE_MAX, best_attempt = 0;
  const std::size_t attempts = std::max<std::size_t>(1, opt_.inner_attempts);
  attempts_.clear();
  for (std::size_t a = 0; a < attempts; ++a) {
    if (a > 0) r_.mapped.points = after_v4;
    v5(a);
    relax("v6", constrained_);
    Attempt at;
    if (opt_.side_check || opt_.global_untangle) at.after_v6 = r_.mapped.points;
    correct("v7", true);
    std::size_t bad = left();
    // When v7 leaves tets: the side check (mapping/volume/side_check.h).
    // Only then: v7's outcome from a better start is not always better (on
    // a hand-made chain defect of our brain, certified from the paper's v6,
    // 1-22 tets stayed with the check), while on a TetGen brain v6 had left
    // 1008 free vertices of the background inside putamen 51 and v7 189
    // tets around them (59 with the check).
    if (bad > 0 && opt_.side_check) bad = again(at.after_v6, [&] { side_check(); }, "from v6 without the side check", bad);
    if (bad < best) {
      best = bad;
      best_attempt = a;
    }
    if (bad == 0) return;
    if (!opt_.global_untangle) at.after_v6 = {};  // only the last resort reads it after the attempt
    at.end = r_.mapped.points;
    at.bad = bad;
    at.inner = inner_;
    at.poses = r_.inner_targets;
    attempts_.push_back(std::move(at));
  }
  if (best_attempt + 1 == attempts) return;  // the last attempt is the best: nothing to restore
  const Attempt& b = attempts_[best_attempt];
  inner_ = b.inner;
  r_.inner_targets = b.poses;
  keep("v7", b.end,
       "the best of " + std::to_string(attempts) + " attempts of v5-v7 kept: attempt " + std::to_string(best_attempt + 1));
}

// The global untangling, a last resort after the final corrections have
// left tets (VsdmOptions::global_untangle): from each attempt's v6 output in
// turn, the untangling (untangle()) and v7 again, keeping per attempt the
// run that leaves fewer and stopping at the first that leaves none; then the
// best attempt's v8 and final corrections. When that map leaves no fewer
// tets than the one before it, that one is restored (a "v8" entry), with
// its targets and Table 1. Only a map that fails without it reaches it, so
// every map that certifies without it is the same bytes as without it.
// Methods 1 and 2 move one vertex (or one small region) at a time; on a
// 3-pyramid TetGen kidney they took v6's 3,863 non-positive tets to 176-259
// and jammed there, while the untangling left 30, which v7 cleared
// (docs/volume_mapping.md).
void Pipeline::untangled_pass() {
  const std::size_t before = untangled_from_ = left();
  std::vector<Point3> map_before = r_.mapped.points;
  const std::vector<EllipsoidTarget> inner_before = inner_;
  const std::vector<EllipsoidPose> poses_before = r_.inner_targets;
  const Table1 table_before = r_.table;
  const std::size_t rounds_before = final_rounds_, left_before_final = before_final_;
  std::size_t best = SIZE_MAX, best_attempt = 0, last = 0;
  std::vector<Point3> best_points;
  for (std::size_t a = 0; a < attempts_.size(); ++a) {
    const Attempt& at = attempts_[a];
    inner_ = at.inner;
    r_.inner_targets = at.poses;
    keep("v7", at.end,
         "global untangling from attempt " + std::to_string(a + 1) + " of v5-v7 (its v7 output again, " +
             std::to_string(at.bad) + " non-positive tets)");
    const std::size_t bad = again(at.after_v6, [&] { untangle(); }, "without the global untangling", at.bad);
    last = a;
    if (bad < best) {
      best = bad;
      best_attempt = a;
      if (bad > 0 && a + 1 < attempts_.size()) best_points = r_.mapped.points;
    }
    if (bad == 0) break;
  }
  if (best_attempt != last) {
    inner_ = attempts_[best_attempt].inner;
    r_.inner_targets = attempts_[best_attempt].poses;
    keep("v7", std::move(best_points),
         "the best of " + std::to_string(last + 1) + " untangled attempts of v5-v7 kept: attempt " +
             std::to_string(best_attempt + 1));
  }
  preserve("v8", constrained_);
  final_corrections();
  untangled_left_ = left();
  if (untangled_left_ < before) return;
  inner_ = inner_before;
  r_.inner_targets = poses_before;
  r_.table = table_before;
  final_rounds_ = rounds_before;
  before_final_ = left_before_final;
  keep("v8", std::move(map_before),
       "kept: the map without the global untangling (" + std::to_string(before) + " non-positive tets, " +
           std::to_string(untangled_left_) + " with it)");
}

// After v8, while tets are left (VsdmOptions::final_corrections): rounds of
// the correction again from v8's output, then v8 again (its free vertices
// in another seeded order). v8 moves every free vertex of the ball and can
// unlock a jam that v7 left: on brain_tetgen_q12 (TetGen, 665k tets) the
// first round took 45 tets to 28. A round whose correction lowers nothing
// is undone (a "v8" entry holding v8's output again), and the next round
// starts from v8 in another order; so the map handed on is always a v8
// output with no more tets than the last. Table 1 keeps the first v8's
// "before" (the state after v7, as the paper's) and the last v8's "after".
void Pipeline::final_corrections() {
  const bool with_inner = !spec_.inner.empty();
  const VolumeDistortion before_v8 = r_.table.before_v8;
  before_final_ = left();
  for (std::size_t round = 1; round <= opt_.final_corrections; ++round) {
    const std::size_t bad = left();
    if (bad == 0) break;
    final_rounds_ = round;
    std::vector<Point3> v8_output = r_.mapped.points;
    correct(with_inner ? "v7" : "v3", with_inner, true);
    const std::size_t now = left();
    if (now >= bad) {
      keep("v8", std::move(v8_output), "kept: v8's output (the correction after it left " + std::to_string(now) +
                                           " non-positive tets, " + std::to_string(bad) + " before it)");
      if (round == opt_.final_corrections) break;
    }
    preserve("v8", constrained_, round);
  }
  r_.table.before_v8 = before_v8;
}

// The map's certificate on the positions in memory (the file's is the
// caller's; shortest round-trip writing makes them the same doubles).
bool Pipeline::certifies_in_memory() {
  std::vector<InnerStructure> structures;
  for (std::size_t k = 0; k < inner_.size(); ++k) structures.push_back({spec_.inner[k].labels, ims_tris_[k], &inner_[k]});
  return certify_volume_map(r_.mapped, topo_, *outer_, structures).certified();
}

void Pipeline::v9() {
  const auto t0 = Clock::now();
  VsdmStage st;
  st.name = "v9";
  st.title = "max-min quality optimisation, OMS and IMS along their targets (issue 13)";
  const std::vector<Point3> before = r_.mapped.points;
  const bool certified_before = certifies_in_memory();
  std::vector<ConstrainedSurface> surfaces;
  surfaces.push_back({outer_.get(), oms_tris_});
  QualityOptimizationOptions qo;
  qo.goal = opt_.quality_goal;
  qo.max_passes = opt_.quality_passes;
  qo.threads = r_.threads;
  qo.min_r_angle = r_.table.after_v8.r_angle;
  qo.min_r_vol = r_.table.after_v8.r_vol;
  qo.surface_of.assign(r_.mapped.points.size(), -1);
  for (std::size_t v = 0; v < oms_.size(); ++v)
    if (oms_[v]) qo.surface_of[v] = 0;
  for (std::size_t k = 0; k < inner_.size(); ++k) {
    surfaces.push_back({&inner_[k], ims_tris_[k]});
    for (const Triangle& t : ims_tris_[k])
      for (const std::int32_t v : t) qo.surface_of[v] = static_cast<std::int32_t>(k + 1);
  }
  qo.progress = [&](const QualityOptimizationOptions::Progress& p) {
    const std::string what = p.lift ? "region lift" : (p.polish ? "polish sweep " : "pass ") + std::to_string(p.pass);
    progress("v9", p.polish || p.lift || p.pass > qo.max_passes ? -1 : static_cast<double>(p.pass - (p.done ? 0 : 1)) / static_cast<double>(qo.max_passes),
             what + (p.done ? ": " : " (running): ") + std::to_string(p.moves) + (p.lift ? " steps, " : " moves, ") +
                 std::to_string(p.visits) + " visits; " + std::to_string(p.below_floor) +
                 " elements below the floors, smallest score " + fmt(p.min_score));
  };
  const QualityOptimizationReport qr = optimize_quality(r_.mapped, aligned_, topo_, surfaces, qo);
  st.moves = qr.free_moves + qr.surface_moves;
  for (const std::string& note : quality_notes(qr)) st.notes.push_back(note);
  // Every move kept the certificate's conditions; the whole certificate
  // is checked again all the same, and v9 is undone if it cost it.
  if (certified_before && !certifies_in_memory()) {
    r_.mapped.points = before;
    st.notes.push_back("undone: the map certified before v9 and not after it (a bug; please report it)");
  }
  stage_done(st, t0);
}

void Pipeline::table() {
  const VsdmStage& last = r_.stages.back();
  r_.table.inverted = last.census.zero + last.census.negative;
  for (std::size_t k = 0; k < inner_.size(); ++k) {
    SurfaceDistance d = surface_distance(r_.mapped.points, ims_tris_[k], inner_[k], 0, opt_.seed);
    // In the model's units.
    const double u = 1.0 / r_.alignment.scale;
    for (double* x : {&d.model_to_target, &d.target_to_model, &d.e_d, &d.max_model_to_target, &d.max_target_to_model})
      *x *= u;
    r_.table.e_d.push_back(d);
  }
}

VsdmResult Pipeline::run() {
  const auto t0 = Clock::now();
  r_.threads = resolve_threads(opt_.threads);
  pool_ = std::make_unique<ThreadPool>(r_.threads);
  check_input();  // builds topo_
  r_.mapped = model_;
  std::vector<std::vector<std::int32_t>> structures;
  for (const InnerTargetSpec& s : spec_.inner) structures.push_back(s.labels);
  r_.chords = find_chords(model_, topo_, structures, true);
  classes_ = classify_vertices(model_, topo_, structures);
  const std::size_t nv = model_.points.size();
  oms_.assign(nv, 0);
  constrained_.assign(nv, 0);
  r_.vertex_class.assign(nv, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    oms_[v] = classes_.cls[v] == VertexClass::Oms;
    constrained_[v] = classes_.cls[v] != VertexClass::Inner;
    r_.vertex_class[v] = static_cast<std::int32_t>(classes_.cls[v]);
  }
  oms_tris_ = topo_.boundary_triangles();
  for (const InnerTargetSpec& s : spec_.inner) ims_tris_.push_back(label_set_surface(model_, topo_, s.labels));
  outer_ = make_outer_target(spec_);
  r_.check_seconds = seconds_since(t0);
  cpu_mark_ = cpu_seconds();

  align();
  v1();
  relax("v2", oms_);
  correct("v3", false);
  preserve("v4", oms_);
  if (!spec_.inner.empty()) inner_steps();
  preserve("v8", constrained_);
  final_corrections();
  if (left() > 0 && opt_.global_untangle && !attempts_.empty()) untangled_pass();
  std::vector<Attempt>().swap(attempts_);  // their points are not needed past here
  r_.table.final_figures = r_.table.after_v8;
  if (opt_.quality_passes > 0 && r_.stages.back().census.all_positive()) {
    v9();
    r_.table.final_figures = volume_distortion(aligned_, r_.mapped, r_.threads);
  }
  table();
  r_.all_positive = r_.stages.back().census.all_positive();
  if (!r_.all_positive) {
    const Census& c = r_.stages.back().census;
    r_.failure = std::to_string(c.zero + c.negative) + " non-positive tets are left after v8 (see the v3/v7 notes)";
    if (final_rounds_ > 0)
      r_.failure += " and " + std::to_string(final_rounds_) + (final_rounds_ == 1 ? " round" : " rounds") +
                    " of final corrections (" + std::to_string(before_final_) + " -> " +
                    std::to_string(c.zero + c.negative) + "; --final-corrections N allows more)";
    if (untangled_left_ != SIZE_MAX)
      r_.failure += "; then the global untangling from each attempt's v6 " +
                    (untangled_left_ < untangled_from_
                         ? "took them from " + std::to_string(untangled_from_) + " to " + std::to_string(untangled_left_)
                         : "left " + std::to_string(untangled_left_) + ", no fewer than the " +
                               std::to_string(untangled_from_) + " without it, so the map without it is kept");
    // Tets left at a structure's sharp tips: the repair that can reach them
    // is prepare's, which blunts them by default (unless --keep-tips, or
    // where its rounds or budget stopped it). On brain_tetgen_q12 and _a2
    // (TetGen) every tet left sat there, and with the tips blunted both
    // certify; on the corpus's handles it left as many or more, hence "may
    // help": there the tips are on the spikes that prepare's cut leaves
    // (its stubs), and the budget that takes them is in prepare's notes.
    std::vector<std::int32_t> bad = c.negative_ids;
    bad.insert(bad.end(), c.zero_ids.begin(), c.zero_ids.end());
    const std::string sharp = sharp_near(bad);
    if (!sharp.empty())
      r_.failure += "; they are" + sharp.substr(1) +
                    ": vsdm prepare may help (by default it takes a structure's tets at such tips out of it, and "
                    "the spikes its cuts leave, within its budget; its notes name what it left and the "
                    "--max-relabel-share that would take it)";
    std::size_t oc = r_.chords.total_outer() + r_.chords.no_free_vertex;
    for (const std::size_t n : r_.chords.four_ims_outside) oc += n;
    if (oc > 0)
      r_.failure += "; the model has outer chords or tets without a free vertex (see the align notes): vsdm prepare "
                    "removes them";
  }
  return std::move(r_);
}

}  // namespace

VsdmResult run_vsdm(const TetMesh& model, const VolumeTargetSpec& target, const VsdmOptions& options) {
  if (target.sphere ? !(target.outer.axes[0] > 0) : !(target.outer.axes[0] > 0 && target.outer.axes[1] > 0 && target.outer.axes[2] > 0))
    throw VsdmInputError("the outer target needs positive semi-axes");
  Pipeline p(model, target, options);
  return p.run();
}

}  // namespace vsdm
