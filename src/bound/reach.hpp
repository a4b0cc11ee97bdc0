// Where the UAV can be in a slot: the intersection of the disc it can reach from q_I and the
// disc from which it can still reach q_F (docs/BOUND.md, ingredient 1), and the distance from
// a ground point to that region.
#pragma once

#include <algorithm>
#include <cmath>

#include "uavrelay/scenario.hpp"

namespace uavrelay::bound_detail {

struct Disc {
  Vec2 center;
  double radius = 0;
};

inline double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

inline bool contains(const Disc& d, Vec2 p, double slack) { return distance(d.center, p) <= d.radius + slack; }

// The point of the disc closest to p.
inline Vec2 project(const Disc& d, Vec2 p) {
  const double r = distance(d.center, p);
  if (r <= d.radius || r == 0.0) return p;
  const double t = d.radius / r;
  return {d.center.x + (p.x - d.center.x) * t, d.center.y + (p.y - d.center.y) * t};
}

// Distance from p to the intersection of two discs, which must be non-empty. The closest point
// of an intersection of two discs is the projection onto one disc if it lies in the other,
// else a point where the two circles cross. Returns a value never above the true distance: each
// candidate is a point of the region (up to `slack` metres), and the result is at least the
// trivial lower bound max(|p - c1| - r1, |p - c2| - r2, 0) minus the slack.
inline double distance_to_intersection(const Disc& a, const Disc& b, Vec2 p) {
  const double scale = 1.0 + std::max({std::abs(a.center.x), std::abs(a.center.y), std::abs(b.center.x),
                                       std::abs(b.center.y), a.radius, b.radius, std::abs(p.x), std::abs(p.y)});
  const double slack = 1e-9 * scale;
  if (contains(a, p, 0) && contains(b, p, 0)) return 0.0;
  double best = INFINITY;
  const Vec2 on_a = project(a, p), on_b = project(b, p);
  if (contains(b, on_a, slack)) best = std::min(best, distance(p, on_a));
  if (contains(a, on_b, slack)) best = std::min(best, distance(p, on_b));
  const double c = distance(a.center, b.center);
  if (c > 0 && c <= a.radius + b.radius + slack && c >= std::abs(a.radius - b.radius) - slack) {
    // Circle-circle crossing: along the centre line at x from a's centre, half-chord h.
    const double x = (c * c + a.radius * a.radius - b.radius * b.radius) / (2 * c);
    const double h = std::sqrt(std::max(0.0, a.radius * a.radius - x * x));
    const Vec2 u{(b.center.x - a.center.x) / c, (b.center.y - a.center.y) / c};
    const Vec2 mid{a.center.x + u.x * x, a.center.y + u.y * x};
    for (double sign : {1.0, -1.0}) best = std::min(best, distance(p, {mid.x - sign * h * u.y, mid.y + sign * h * u.x}));
  }
  const double trivial = std::max({distance(p, a.center) - a.radius, distance(p, b.center) - b.radius, 0.0});
  if (!std::isfinite(best)) best = trivial;  // numerically degenerate: the always-valid bound
  return std::max(0.0, std::max(best, trivial) - slack);
}

}  // namespace uavrelay::bound_detail
