#pragma once
// A summary of one per-element figure (a tet's mean ratio, its volume-share
// ratio, its inversion margin, a triangle's area-share ratio): smallest
// value and where, percentiles, counts below thresholds, a histogram, and
// the worst elements by id. What the quality reports of vsdm map and vsdm
// check print and write (docs/quality.md). Binary64 figures.

#include <cstdint>
#include <utility>
#include <vector>

namespace vsdm {

struct DistributionOptions {
  /// Percentiles (in %) to report, by the nearest-rank rule.
  std::vector<double> percentiles{0.1, 1, 5, 50};
  /// Count the values strictly below each of these.
  std::vector<double> thresholds{0.01, 0.1};
  /// Histogram bin edges, ascending: bin 0 holds values below edges[0],
  /// bin i values in [edges[i-1], edges[i]), the last bin values at or
  /// above edges.back(). Empty: no histogram.
  std::vector<double> edges;
  /// How many of the smallest values to list with their element ids.
  std::size_t worst = 10;
};

/// Edges 0, 0.05, ..., 1 (a figure in [0, 1] such as the mean ratio; bin 0
/// holds the negative values of inverted elements).
std::vector<double> unit_interval_edges();
/// Edges at the powers of ten from 10^lo to 10^hi (ratios, margins).
std::vector<double> decade_edges(int lo, int hi);

struct Distribution {
  std::size_t count = 0;
  double min = 0, max = 0, mean = 0;
  std::int32_t min_id = -1;                            ///< an element with the smallest value
  std::vector<std::pair<double, double>> percentiles;  ///< (percent, value)
  std::vector<std::pair<double, std::size_t>> below;   ///< (threshold, count strictly below)
  std::vector<double> edges;                           ///< as in the options
  std::vector<std::size_t> histogram;                  ///< edges.size() + 1 bins (empty without edges)
  std::vector<std::pair<std::int32_t, double>> worst;  ///< the smallest values, ascending, with ids
  /// The count below `threshold` if it is one of the options' thresholds.
  std::size_t count_below(double threshold) const;
};

/// Summarises values[i] of element i. NaN values are not allowed
/// (std::invalid_argument: a figure that could not be computed must say so
/// before it gets here). An empty vector gives an empty summary.
Distribution summarize(const std::vector<double>& values, const DistributionOptions& options = {});

}  // namespace vsdm
