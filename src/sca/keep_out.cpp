// The keep-outs of one UAV beside the others (keep_out.hpp); the solve itself is in solver.cpp.
#include "sca/keep_out.hpp"

#include <cmath>

namespace uavrelay::sca {

std::vector<ScaledKeepOut> scale_keep_outs(const KeepOutRequest& request, const Scenario& scenario) {
  std::vector<ScaledKeepOut> out;
  if (request.min_separation_m <= 0) return out;
  const double h = scenario.altitude_m;
  const double needed = request.min_separation_m + request.margin_m;
  for (const KeepOutTrajectory& other : request.others) {
    const double climb = std::abs(other.altitude_m - h);
    if (climb >= request.min_separation_m) continue;  // apart in every slot whatever the paths
    if (other.trajectory_m.size() != static_cast<std::size_t>(scenario.slots))
      throw InputError({{"keep_out.trajectory_m", std::string("must have one point per slot")}});
    ScaledKeepOut scaled;
    scaled.clearance = std::sqrt(needed * needed - climb * climb) / h;
    for (const Vec2& q : other.trajectory_m) scaled.position.push_back({q.x / h, q.y / h});
    out.push_back(std::move(scaled));
  }
  return out;
}

bool clears_keep_outs(const KeepOutRequest& request, const Scenario& scenario, const std::vector<Vec2>& trajectory_m) {
  if (request.min_separation_m <= 0) return true;
  for (const KeepOutTrajectory& other : request.others) {
    const double climb = other.altitude_m - scenario.altitude_m;
    for (std::size_t n = 0; n < trajectory_m.size() && n < other.trajectory_m.size(); ++n) {
      const double dx = trajectory_m[n].x - other.trajectory_m[n].x, dy = trajectory_m[n].y - other.trajectory_m[n].y;
      if (std::sqrt(dx * dx + dy * dy + climb * climb) < request.min_separation_m) return false;
    }
  }
  return true;
}

}  // namespace uavrelay::sca
