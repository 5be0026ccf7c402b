#pragma once
/// Turns a recording into the data the HTML page draws: tracks, sampled splines, separation.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "swarm/report/recording.h"

namespace swarm::report {

/// How densely the page's (and the MCAP export's) curves and clouds are sampled.
struct ReportOptions {
  int spline_samples = 200;      ///< points per trajectory revision in the x/y/z plots
  int separation_samples = 600;  ///< time samples of the minimum pairwise separation
  /// Point-cloud obstacles are drawn as the centres of the occupied cells of a voxel grid this
  /// fine (a scan or OctoMap export can hold ~10^5 points, too many for a page or a scene)...
  double cloud_voxel_m = 0.2;
  /// ...coarsened (cell size doubled) until at most this many cells remain.
  int cloud_max_points = 20000;
  /// Empty string when valid, else the field and its bad value.
  std::string validate() const;
};

/// An sRGB colour, components in [0, 1].
struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

/// The colour a vehicle is drawn in everywhere (page, legend, MCAP): golden-angle hues from
/// its id, HSL(id·137.508°, 70 %, 45 %), so ids keep their colour across runs and tools.
Rgb vehicleColor(int vehicle_id);
/// "#rrggbb" of a colour.
std::string cssColor(const Rgb& c);

/// A point cloud reduced to one point per occupied voxel.
struct DownsampledCloud {
  double voxel_m = 0.0;      ///< cell size used (>= the requested one)
  std::size_t input = 0;     ///< points before reduction
  std::vector<Vec3> points;  ///< cell centres, in ascending cell order (deterministic)
};

/// The centres of the cells of a voxel grid of size voxel_m (anchored at the origin) that hold
/// at least one point and face an empty cell of the cloud's box (a map whose unknown space is
/// filled shows its walls, not a solid block; a cloud with no empty cell shows whole); the cell
/// size is doubled until at most max_points cells remain.
DownsampledCloud voxelDownsample(const std::vector<Vec3>& points, double voxel_m,
                                 std::size_t max_points);

/// Every point-cloud obstacle of the recording's header, together, downsampled per options.
DownsampledCloud obstacleCloud(const Recording& rec, const ReportOptions& options);

/// Position of a vehicle at wall time t from its flown states (sorted by time_s), linearly
/// interpolated and held constant before the first and after the last sample.
Vec3 flownPositionAt(const std::vector<StateSample>& sorted_states, double t);

/// The flown states of each vehicle, sorted by sender time.
std::map<int, std::vector<StateSample>> statesByVehicle(const Recording& rec);

/// Minimum pairwise distance between flown positions at wall time t (infinity for < 2 vehicles).
double minSeparationAt(const std::map<int, std::vector<StateSample>>& tracks, double t);

/// The minimum pairwise separation sampled evenly over the flown time range.
struct SeparationSeries {
  std::vector<double> t_wall_s;  ///< sample times (sender wall clock, UNIX seconds)
  std::vector<double> d_m;       ///< minimum pairwise distance at each time
};

/// `samples` evenly spaced samples between the first and last flown state (empty for fewer
/// than two vehicles with states).
SeparationSeries separationSeries(const std::map<int, std::vector<StateSample>>& tracks,
                                  int samples);

/// Distance from p to the nearest obstacle at wall time t_wall_s: the header's solids (exact
/// signed distance), its point clouds (nearest point) and the scripted obstacles that exist at
/// t_wall_s (ground truth played from the launch epoch). Built once per recording.
class ObstacleDistance {
 public:
  explicit ObstacleDistance(const Recording& rec);
  ~ObstacleDistance();
  /// +infinity when there is no obstacle.
  double at(const Vec3& p, double t_wall_s) const;

 private:
  struct Clouds;
  const Recording& rec_;
  std::optional<double> epoch_s_;
  std::unique_ptr<Clouds> clouds_;
};

/// The table "Knot vectors: ours vs <source>" (issue 14): for each vehicle the reference lists,
/// its final revision's knots cut (not rounded) to the reference's decimals, the reference's
/// values, and whether config::ReferenceKnots::matches accepts them; `source` and `decimals`
/// beside. A vehicle without a revision in the recording has null knots and no match.
nlohmann::json knotComparison(const Recording& rec, const config::ReferenceKnots& reference);

/// Everything the page shows, as one JSON document (times in wall seconds from the header's
/// start_time_s for replay and separation, simulated seconds for the x/y/z plots). With a
/// `reference` that lists knots, `reference_knots` holds knotComparison (else null).
nlohmann::json buildReportData(const Recording& rec, const ReportOptions& options,
                               const config::ReferenceKnots* reference = nullptr);

}  // namespace swarm::report
