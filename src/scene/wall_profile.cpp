#include "gransph/scene/wall_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gransph {

namespace {

/// Unit normal on the right of a -> b: outward, with the material on the left.
Point2 outward_normal(const Point2& a, const Point2& b) {
  const double tx = b[0] - a[0], tz = b[1] - a[1], l = std::hypot(tx, tz);
  return {tz / l, -tx / l};
}

}  // namespace

WallProfile::WallProfile(std::vector<Point2> vertices) : v_(std::move(vertices)) {
  if (v_.size() < 2) throw std::invalid_argument("a wall profile needs at least two vertices");
  // Drop repeated vertices (a zero-length segment has no normal).
  v_.erase(std::unique(v_.begin(), v_.end()), v_.end());
}

WallProfile WallProfile::offset(double distance) const {
  const std::size_t n = v_.size();
  std::vector<Point2> out(n);
  for (std::size_t j = 0; j < n; ++j) {
    Point2 m;
    if (j == 0) {
      m = outward_normal(v_[0], v_[1]);
    } else if (j + 1 == n) {
      m = outward_normal(v_[n - 2], v_[n - 1]);
    } else {
      // Mitre: the point at `distance` from both segments' lines, (n1 + n2) / (1 + n1.n2).
      const Point2 a = outward_normal(v_[j - 1], v_[j]), b = outward_normal(v_[j], v_[j + 1]);
      const double c = 1.0 + a[0] * b[0] + a[1] * b[1];
      m = {(a[0] + b[0]) / c, (a[1] + b[1]) / c};
    }
    out[j] = {v_[j][0] + distance * m[0], v_[j][1] + distance * m[1]};
  }
  return WallProfile(std::move(out));
}

double WallProfile::length() const {
  double l = 0.0;
  for (std::size_t j = 1; j < v_.size(); ++j) l += std::hypot(v_[j][0] - v_[j - 1][0], v_[j][1] - v_[j - 1][1]);
  return l;
}

std::vector<ProfilePoint> WallProfile::sample(double spacing) const {
  const double total = length();
  const long count = std::max(1L, std::lround(total / spacing));
  const double ds = total / static_cast<double>(count);
  std::vector<ProfilePoint> points;
  points.reserve(static_cast<std::size_t>(count));
  std::size_t seg = 1;
  double seg_start = 0.0;  // arc length at v_[seg - 1]
  for (long k = 0; k < count; ++k) {
    const double s = (static_cast<double>(k) + 0.5) * ds;
    double seg_len = std::hypot(v_[seg][0] - v_[seg - 1][0], v_[seg][1] - v_[seg - 1][1]);
    while (s > seg_start + seg_len && seg + 1 < v_.size()) {
      seg_start += seg_len;
      ++seg;
      seg_len = std::hypot(v_[seg][0] - v_[seg - 1][0], v_[seg][1] - v_[seg - 1][1]);
    }
    const double t = std::clamp((s - seg_start) / seg_len, 0.0, 1.0);
    const Point2& a = v_[seg - 1];
    const Point2& b = v_[seg];
    points.push_back({{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])}, ds});
  }
  return points;
}

}  // namespace gransph
