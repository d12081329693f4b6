#pragma once
// The container's wall as a profile: the polyline the wall traces in the meridian plane (r, z)
// of a cylindrical silo, or in the (x, z) plane of a plane-strain one, traversed with the
// material on its left. The body-fitted build (silo_fitted.cpp) lays its wall layers on offsets
// of this profile and spreads particles evenly along each offset by arc length, so curved and
// inclined walls are smooth instead of staircases cut from a lattice.
#include <array>
#include <vector>

namespace gransph {

using Point2 = std::array<double, 2>;

/// A point on an offset profile and the arc length per point around it (m).
struct ProfilePoint {
  Point2 x;
  double ds;
};

class WallProfile {
 public:
  explicit WallProfile(std::vector<Point2> vertices);

  /// The profile moved outward (away from the material) by `distance`. Corners are mitred: the
  /// offset segments meet where their lines cross, which is where the level set max(d_i) of the
  /// segments' half-planes reaches `distance`, so nested offsets fill a corner with no gap.
  WallProfile offset(double distance) const;

  /// Points spread evenly by arc length: round(L / spacing) of them (at least one), each at the
  /// middle of its share of the length L.
  std::vector<ProfilePoint> sample(double spacing) const;

  double length() const;
  const std::vector<Point2>& vertices() const { return v_; }

 private:
  std::vector<Point2> v_;
};

}  // namespace gransph
