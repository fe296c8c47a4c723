// mapping/metrics/distribution.h: summaries against hand-counted values.
#include "mapping/metrics/distribution.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <catch2/catch.hpp>

TEST_CASE("summarize: min, percentiles by nearest rank, counts below, histogram, worst", "[distribution]") {
  // Ten values, element i holds values[i].
  const std::vector<double> v{0.5, 0.05, 0.9, 0.005, 0.3, 0.05, -0.2, 1.0, 0.7, 0.2};
  vsdm::DistributionOptions o;
  o.percentiles = {10, 50, 100};
  o.edges = {0, 0.1, 0.5, 1};
  o.worst = 3;
  const vsdm::Distribution d = vsdm::summarize(v, o);
  CHECK(d.count == 10);
  CHECK(d.min == -0.2);
  CHECK(d.min_id == 6);
  CHECK(d.max == 1.0);
  CHECK(d.mean == Approx(3.505 / 10));
  // Sorted: -0.2 0.005 0.05 0.05 0.2 0.3 0.5 0.7 0.9 1.0
  REQUIRE(d.percentiles.size() == 3);
  CHECK(d.percentiles[0].second == -0.2);  // rank ceil(1) = 1
  CHECK(d.percentiles[1].second == 0.2);   // rank 5
  CHECK(d.percentiles[2].second == 1.0);
  CHECK(d.count_below(0.01) == 2);
  CHECK(d.count_below(0.1) == 4);
  CHECK_THROWS_AS(d.count_below(0.2), std::invalid_argument);
  // Bins: < 0 | [0, 0.1) | [0.1, 0.5) | [0.5, 1) | >= 1
  CHECK(d.histogram == std::vector<std::size_t>{1, 3, 2, 3, 1});
  // Ties (0.05 at elements 1 and 5) by id.
  REQUIRE(d.worst.size() == 3);
  CHECK(d.worst[0] == std::pair<std::int32_t, double>{6, -0.2});
  CHECK(d.worst[1] == std::pair<std::int32_t, double>{3, 0.005});
  CHECK(d.worst[2] == std::pair<std::int32_t, double>{1, 0.05});
}

TEST_CASE("summarize: empty input, NaN refused, standard edges", "[distribution]") {
  const vsdm::Distribution e = vsdm::summarize({});
  CHECK(e.count == 0);
  CHECK(e.worst.empty());
  CHECK_THROWS_AS(vsdm::summarize({1.0, std::nan("")}), std::invalid_argument);
  const std::vector<double> u = vsdm::unit_interval_edges();
  CHECK(u.size() == 21);
  CHECK(u.front() == 0.0);
  CHECK(u.back() == 1.0);
  const std::vector<double> d = vsdm::decade_edges(-2, 1);
  REQUIRE(d.size() == 4);
  CHECK(d[0] == Approx(0.01));
  CHECK(d[3] == Approx(10));
}

TEST_CASE("summarize agrees with a sort of the ids by (value, id), ties and signed zeros included", "[distribution]") {
  // The oracle: the ids sorted by (value, id), every figure read off them.
  std::uint64_t x = 88172645463325252ull;
  for (const std::size_t n : {1u, 2u, 7u, 1000u}) {
    std::vector<double> v(n);
    for (double& y : v) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      const int k = static_cast<int>(x % 9);
      y = k == 0 ? 0.0 : k == 1 ? -0.0 : static_cast<double>(k % 5) * 0.25 - 0.5;  // few values, many ties
    }
    std::vector<std::int32_t> ids(n);
    for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<std::int32_t>(i);
    std::sort(ids.begin(), ids.end(), [&](std::int32_t a, std::int32_t b) { return v[a] < v[b] || (v[a] == v[b] && a < b); });
    for (const std::size_t worst : {0u, 1u, 5u}) {
      vsdm::DistributionOptions o;
      o.percentiles = {0.1, 10, 50, 99, 100};
      o.thresholds = {-0.25, 0.0, 0.3};
      o.worst = worst;
      const vsdm::Distribution d = vsdm::summarize(v, o);
      INFO("n " << n << ", worst " << worst);
      CHECK(d.min_id == ids.front());
      CHECK(std::signbit(d.min) == std::signbit(v[ids.front()]));
      CHECK(std::signbit(d.max) == std::signbit(v[ids.back()]));
      CHECK(d.max == v[ids.back()]);
      REQUIRE(d.worst.size() == std::min(worst, n));
      for (std::size_t i = 0; i < d.worst.size(); ++i) CHECK(d.worst[i].first == ids[i]);
      for (std::size_t p = 0; p < o.percentiles.size(); ++p) {
        const double rank = std::ceil(o.percentiles[p] / 100.0 * static_cast<double>(n));
        const double want = v[ids[static_cast<std::size_t>(std::max(1.0, rank)) - 1]];
        CHECK(d.percentiles[p].second == want);
        CHECK(std::signbit(d.percentiles[p].second) == std::signbit(want));
      }
      for (const double t : o.thresholds)
        CHECK(d.count_below(t) == static_cast<std::size_t>(std::count_if(v.begin(), v.end(), [&](double y) { return y < t; })));
    }
  }
}
