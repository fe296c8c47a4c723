#include "mapping/metrics/map_quality.h"

#include <cstdio>
#include <functional>

#include "kernel/exact/inversion_margin.h"
#include "kernel/parallel/thread_pool.h"
#include "mapping/metrics/tet_quality.h"
#include "mapping/short_number.h"

namespace vsdm {
namespace {

DistributionOptions options(std::vector<double> edges, std::size_t worst) {
  DistributionOptions o;
  o.edges = std::move(edges);
  o.worst = worst;
  return o;
}

// The figures are independent jobs, run one per chunk on a pool: each job
// writes its own fields, so the result is the same for any number of
// threads (and an exception is that of the lowest job, as
// ThreadPool::for_chunks rethrows it).
void run_jobs(unsigned threads, const std::vector<std::function<void()>>& jobs) {
  ThreadPool pool(threads);
  pool.for_chunks(jobs.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) jobs[i]();
  });
}

std::vector<std::function<void()>> mesh_quality_jobs(const TetMesh& mesh, std::size_t worst, MeshQuality& q) {
  return {[&mesh, worst, &q] {
            q.mean_ratio = mean_ratios(mesh);
            q.mean_ratio_summary = summarize(q.mean_ratio, options(unit_interval_edges(), worst));
          },
          [&mesh, worst, &q] {
            q.margin = inversion_margins(mesh);
            DistributionOptions mo = options(decade_edges(-16, 0), worst);
            mo.thresholds = {kFloat32UnitRoundoff, 1e-6, 1e-4};
            q.margin_summary = summarize(q.margin, mo);
            q.below_float32_margin = q.margin_summary.count_below(kFloat32UnitRoundoff);
          },
          [&mesh, &q] { q.float32 = float32_census(mesh); }};
}

}  // namespace

MeshQuality mesh_quality(const TetMesh& mesh, std::size_t worst, unsigned threads) {
  MeshQuality q;
  run_jobs(threads, mesh_quality_jobs(mesh, worst, q));
  return q;
}

MapQuality map_quality(const TetMesh& model, const TetMesh& mapped, const std::vector<SurfaceInput>& surfaces,
                       const QualityFloors& floors, std::size_t worst, unsigned threads) {
  MapQuality q;
  q.floors = floors;
  std::vector<std::function<void()>> jobs{[&] {
    q.volume_share = volume_share_ratios(model, mapped);
    q.volume_share_summary = summarize(q.volume_share, options(decade_edges(-6, 2), worst));
  }};
  for (std::function<void()>& j : mesh_quality_jobs(mapped, worst, q.mapped)) jobs.push_back(std::move(j));
  jobs.push_back([&] { q.model_mean_ratio = summarize(mean_ratios(model), options(unit_interval_edges(), worst)); });
  q.surfaces.resize(surfaces.size());
  jobs.push_back([&] {
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
      SurfaceQuality& sq = q.surfaces[i];
      sq.name = surfaces[i].name;
      const TriangleRatios r = triangle_ratios(model.points, mapped.points, surfaces[i].triangles);
      sq.area_share = r.area_share;
      sq.angle = r.angle;
      sq.area_share_summary = summarize(sq.area_share, options(decade_edges(-6, 2), worst));
      sq.angle_summary = summarize(sq.angle, options(decade_edges(-6, 2), worst));
    }
  });
  run_jobs(threads, jobs);
  q.area_share_ok = true;
  for (const SurfaceQuality& sq : q.surfaces)
    q.area_share_ok = q.area_share_ok && (sq.area_share.empty() || sq.area_share_summary.min >= floors.area_share);
  q.volume_share_ok = q.volume_share.empty() || q.volume_share_summary.min >= floors.volume_share;
  q.mean_ratio_ok = q.mapped.mean_ratio.empty() ||
                    q.mapped.mean_ratio_summary.min >= floors.mean_ratio_of_model * q.model_mean_ratio.min;
  q.float32_ok = q.mapped.float32.certified();
  return q;
}

std::vector<std::string> MapQuality::floor_lines() const {
  std::vector<std::string> l;
  const auto mark = [](bool ok) { return std::string(ok ? "met    " : "NOT met"); };
  l.push_back(mark(volume_share_ok) + " volume share >= " + short_number(floors.volume_share) +
              " x the model's: smallest " + short_number(volume_share_summary.min) + " (tet " +
              std::to_string(volume_share_summary.min_id) + "), " +
              std::to_string(volume_share_summary.count_below(0.01)) + " tets below 0.01");
  for (const SurfaceQuality& s : surfaces)
    l.push_back(mark(s.area_share.empty() || s.area_share_summary.min >= floors.area_share) + " " + s.name +
                " area share >= " + short_number(floors.area_share) + " x the model's: smallest " +
                short_number(s.area_share_summary.min) + " (triangle " + std::to_string(s.area_share_summary.min_id) +
                ")");
  l.push_back(mark(mean_ratio_ok) + " worst mean ratio >= " + short_number(floors.mean_ratio_of_model) +
              " x the model's worst (" + short_number(model_mean_ratio.min) +
              "): " + short_number(mapped.mean_ratio_summary.min) + " (tet " +
              std::to_string(mapped.mean_ratio_summary.min_id) + ")");
  l.push_back(mark(float32_ok) + " rounded to float32 the map still certifies: " +
              (mapped.float32.census_ran ? std::to_string(mapped.float32.census.zero + mapped.float32.census.negative) +
                                               " non-positive tets after rounding"
                                         : std::to_string(mapped.float32.overflow) + " coordinates overflow float32"));
  return l;
}

}  // namespace vsdm
