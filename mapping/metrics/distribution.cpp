#include "mapping/metrics/distribution.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace vsdm {

std::vector<double> unit_interval_edges() {
  std::vector<double> e;
  for (int i = 0; i <= 20; ++i) e.push_back(i / 20.0);
  return e;
}

std::vector<double> decade_edges(int lo, int hi) {
  std::vector<double> e;
  for (int k = lo; k <= hi; ++k) e.push_back(std::pow(10.0, k));
  return e;
}

std::size_t Distribution::count_below(double threshold) const {
  for (const auto& b : below)
    if (b.first == threshold) return b.second;
  throw std::invalid_argument("Distribution::count_below: no count for that threshold");
}

Distribution summarize(const std::vector<double>& values, const DistributionOptions& opt) {
  Distribution d;
  d.count = values.size();
  d.edges = opt.edges;
  for (const double v : values)
    if (std::isnan(v)) throw std::invalid_argument("summarize: a NaN value");
  if (values.empty()) return d;
  // The values sorted (stable: among equal values the lower id first, so
  // each rank holds the bits of the value a sort of the ids by (value, id)
  // would put there), and the worst ids by a partial sort of the ids only.
  std::vector<double> sorted = values;
  std::stable_sort(sorted.begin(), sorted.end());
  // Ties by id, so the worst list does not depend on the sort's whims.
  const auto less = [&](std::int32_t a, std::int32_t b) {
    return values[a] < values[b] || (values[a] == values[b] && a < b);
  };
  const std::size_t k = std::max<std::size_t>(1, std::min(opt.worst, values.size()));
  std::vector<std::int32_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k), order.end(), less);
  for (std::size_t i = 0; i < std::min(opt.worst, values.size()); ++i) d.worst.push_back({order[i], values[order[i]]});
  d.min_id = order.front();
  d.min = values[order.front()];
  d.max = sorted.back();
  double sum = 0;
  for (const double v : values) sum += v;
  d.mean = sum / static_cast<double>(values.size());
  for (const double p : opt.percentiles) {
    // Nearest rank: the smallest value with at least p % of the values at or below it.
    const double rank = std::ceil(p / 100.0 * static_cast<double>(values.size()));
    const std::size_t i = static_cast<std::size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1;
    d.percentiles.push_back({p, sorted[i]});
  }
  for (const double t : opt.thresholds)
    d.below.push_back({t, static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), t) - sorted.begin())});
  if (!opt.edges.empty()) {
    d.histogram.assign(opt.edges.size() + 1, 0);
    for (const double v : values)
      ++d.histogram[static_cast<std::size_t>(std::upper_bound(opt.edges.begin(), opt.edges.end(), v) - opt.edges.begin())];
  }
  return d;
}

}  // namespace vsdm
