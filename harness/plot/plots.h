#pragma once
/// @file
/// The figures of the paper's evaluation, drawn from plain data: trajectories (Fig. 7, 10),
/// a snapshot of robots, cells and information density (Fig. 8) and box plots of a metric over
/// a parameter grid (Fig. 9, 11). Each Write* function renders SVG or PNG by the extension of
/// its path (FormatFromPath) and depends only on its arguments: equal inputs give byte-identical
/// files on one machine (glyph shapes come from the installed fonts). Each throws
/// std::invalid_argument, naming the offending field (e.g. "robots[2].points[5]"), for
/// non-finite coordinates or values and for an unknown extension, and std::runtime_error naming
/// the path when the file cannot be written.

#include <optional>
#include <string>
#include <vector>

#include "core/geometry/types.h"
#include "harness/plot/image.h"

namespace cuvtrack::plot {

/// A path through the plane, e.g. one robot's or target's positions over a trial.
struct Track {
  int id = 0;                             ///< Picks the colour (robots) and the legend label.
  std::vector<geometry::Vec2> points;     ///< In time order; the first is the start.
  std::optional<geometry::Vec2> goal;     ///< Drawn as a cross when given.
};

/// A Fig. 7 / Fig. 10 style plot of trajectories.
struct TrajectoryPlot {
  std::string title;                 ///< Above the plot; none when empty.
  geometry::Polygon environment;     ///< Outline of E; none when empty.
  std::vector<Track> robots;         ///< Coloured by id, green marker at the start.
  std::vector<Track> targets;        ///< True target paths, thin grey.
};

/// Draws the environment outline, one polyline per robot in a palette colour chosen by its id,
/// a green marker at each robot's start, a cross at each goal, the targets' paths in thin grey
/// with a small grey dot at their starts, a legend and the title. Throws std::invalid_argument
/// also when there is nothing to draw (no environment and no points or goals).
void WriteTrajectoryPlot(const std::string& path, const TrajectoryPlot& plot);

/// A scalar field on a regular grid of square cells of side `cell`: the value of cell (c, r) is
/// values[r * columns + c], its centre origin + ((c + 0.5) cell, (r + 0.5) cell); row 0 is at
/// the bottom (smallest y).
struct GridImage {
  geometry::Vec2 origin = geometry::Vec2::Zero();  ///< Lower-left corner of cell (0, 0).
  double cell = 1.0;                               ///< Side of a cell, > 0.
  int columns = 0;                                 ///< Cells along x, ≥ 0.
  int rows = 0;                                    ///< Cells along y, ≥ 0.
  std::vector<double> values;                      ///< columns · rows values, row by row.
};

/// One robot of a snapshot.
struct SnapshotRobot {
  int id = 0;                                  ///< Picks the colour.
  geometry::Vec2 estimate = geometry::Vec2::Zero();  ///< Estimated position q̂.
  double rho = 0;                              ///< Radius of the uncertainty ball about q̂, ≥ 0.
  std::optional<geometry::Vec2> truth;         ///< True position, a green marker.
  geometry::Polygon cell;                      ///< The robot's cell (CUV or Voronoi); none when empty.
  std::optional<geometry::Polygon> car;        ///< Its collision avoidance region, dashed.
  std::optional<geometry::Vec2> goal;          ///< Its current goal, a red cross.
};

/// A Fig. 8 style snapshot of the team at one time.
struct SnapshotPlot {
  std::string title;                                ///< Above the plot; none when empty.
  geometry::Polygon environment;                    ///< Outline of E; none when empty.
  std::optional<GridImage> density;                 ///< Information density in the background.
  std::vector<SnapshotRobot> robots;                ///< Drawn in order, later ones on top.
  std::vector<geometry::Vec2> true_targets;         ///< Blue dots.
  std::vector<geometry::Vec2> estimated_targets;    ///< Orange diamonds.
};

/// Draws the density in grayscale (white at 0 or less, darker for more, the darkest grey at the
/// largest value), then for every robot its cell outline and dashed CAR in its palette colour,
/// its uncertainty ball, a square at its estimate, a green disc at its true position and a red
/// cross at its goal; then true targets as blue dots, estimated targets as orange diamonds, a
/// legend and the title. Throws std::invalid_argument also for a negative rho, a density whose
/// size does not match columns · rows or whose cell is not positive, and when there is nothing to draw.
void WriteSnapshotPlot(const std::string& path, const SnapshotPlot& plot);

/// The values of one box.
struct BoxSeries {
  std::string name;             ///< Legend label of the series (taken from the first group that has it).
  std::vector<double> values;   ///< Samples; an empty series draws nothing.
};

/// The boxes at one position along x, e.g. one σ value.
struct BoxGroup {
  std::string label;              ///< Under the group, on the x axis.
  std::vector<BoxSeries> series;  ///< Side by side; series k has the same colour in every group.
};

/// A Fig. 9 / Fig. 11 style box plot.
struct BoxPlot {
  std::string title;             ///< Above the plot; none when empty.
  std::string x_label;           ///< Under the x axis.
  std::string y_label;           ///< Left of the y axis, read bottom to top.
  std::vector<BoxGroup> groups;  ///< Left to right.
};

/// Draws the groups along x, within each one box per series coloured by the series' index
/// (black, blue, red, then palette colours), with a legend of the series names, numbered ticks
/// on the y axis, axis labels and the title. Each box is the Summarize of its values: the box
/// spans the quartiles with a line at the median, whiskers reach the most extreme values within
/// 1.5 IQR of the box, and values beyond them are dots.
void WriteBoxPlot(const std::string& path, const BoxPlot& plot);

/// The five-number summary of a sample with Tukey's whiskers.
struct BoxSummary {
  double min = 0;           ///< Smallest value.
  double q1 = 0;            ///< First quartile.
  double median = 0;        ///< Second quartile.
  double q3 = 0;            ///< Third quartile.
  double max = 0;           ///< Largest value.
  double whisker_low = 0;   ///< Smallest value ≥ q1 − 1.5 (q3 − q1).
  double whisker_high = 0;  ///< Largest value ≤ q3 + 1.5 (q3 − q1).
  std::vector<double> outliers;  ///< Values outside the whiskers, ascending.
};

/// Summarizes `values` as WriteBoxPlot draws them. Quartiles interpolate linearly between order
/// statistics (Hyndman & Fan type 7, the default of R and NumPy): for the sorted x_0 ≤ … ≤ x_{n−1},
/// the p-quantile is x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋) with h = (n − 1) p. Throws
/// std::invalid_argument when `values` is empty or holds a non-finite value.
[[nodiscard]] BoxSummary Summarize(std::vector<double> values);

}  // namespace cuvtrack::plot
