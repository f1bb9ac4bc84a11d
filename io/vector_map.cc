// VectorMap storage and its spatial index (SPEC §1: a city map has ~10^4
// lanes, and every scene asks for the lanes meeting [-100,100]^2).
//
// The index is a uniform grid over the union of the lane centerline bounding
// boxes, stored CSR-style (cell_start_ / cell_lanes_). A lane is registered in
// every cell its bounding box covers. A query visits the cells its box covers,
// keeps the lanes whose boxes really intersect it, and reports each lane only
// from one cell (the first cell shared by the lane's and the query's cell
// ranges), so no deduplication pass is needed; a final sort gives increasing
// index order.
//
// Exactness: a cell coordinate is floor((x - origin) / cell_size) clamped to
// the grid. That map is monotone in x under IEEE rounding, so two intervals
// that overlap always have overlapping cell ranges, and the exact Intersects()
// test afterwards makes the result identical to a brute-force scan.
#include "io/vector_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glog/logging.h>

namespace ssli::io {

const char* TurnDirectionName(TurnDirection turn) {
  switch (turn) {
    case TurnDirection::kNone:
      return "NONE";
    case TurnDirection::kLeft:
      return "LEFT";
    case TurnDirection::kRight:
      return "RIGHT";
  }
  LOG(FATAL) << "invalid TurnDirection " << static_cast<int>(turn);
  return "NONE";
}

void VectorMap::AddLane(Lane lane) {
  CHECK_GE(lane.centerline.size(), 2u) << "lane " << lane.id << " needs >= 2 centerline points";
  for (const Eigen::Vector2d& p : lane.centerline) {
    CHECK(std::isfinite(p.x()) && std::isfinite(p.y()))
        << "lane " << lane.id << " has a non-finite centerline point";
  }
  const bool inserted = index_of_id_.emplace(lane.id, NumLanes()).second;
  CHECK(inserted) << "duplicate lane id " << lane.id;
  lanes_.push_back(std::move(lane));
  index_built_ = false;
}

int VectorMap::IndexOf(int64_t id) const {
  auto it = index_of_id_.find(id);
  return it == index_of_id_.end() ? -1 : it->second;
}

const Lane* VectorMap::FindLane(int64_t id) const {
  const int index = IndexOf(id);
  return index < 0 ? nullptr : &lanes_[index];
}

namespace {

// A grid never has more than this many cells per lane (plus a constant), so
// a few far-away lanes cannot blow up memory; cells grow instead.
constexpr double kMaxCellsPerLane = 4.0;
constexpr double kMaxCellsExtra = 16.0;

Box2d CenterlineBox(const Lane& lane) {
  Box2d box{lane.centerline.front(), lane.centerline.front()};
  for (const Eigen::Vector2d& p : lane.centerline) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

// floor((v - origin) / cell) clamped to [0, n - 1]; NaN-free inputs assumed
// except that an infinite cell (single-cell grid) is handled.
int CellCoordinate(double v, double origin, double cell, int n) {
  const double t = (v - origin) / cell;
  if (!(t >= 0.0)) return 0;  // negative, -inf, or NaN from inf / inf
  if (t >= static_cast<double>(n)) return n - 1;
  return std::min(static_cast<int>(t), n - 1);
}

}  // namespace

void VectorMap::BuildIndex() const {
  if (index_built_) return;
  const int n = NumLanes();
  lane_boxes_.resize(n);
  for (int i = 0; i < n; ++i) lane_boxes_[i] = CenterlineBox(lanes_[i]);
  cell_lanes_.clear();
  if (n == 0) {
    grid_nx_ = grid_ny_ = 0;
    cell_start_.assign(1, 0);
    index_built_ = true;
    return;
  }

  Box2d extent = lane_boxes_[0];
  double extent_sum = 0.0;
  for (const Box2d& b : lane_boxes_) {
    extent.min = extent.min.cwiseMin(b.min);
    extent.max = extent.max.cwiseMax(b.max);
    extent_sum += std::max(b.max.x() - b.min.x(), b.max.y() - b.min.y());
  }
  grid_origin_ = extent.min;
  const double width = extent.max.x() - extent.min.x();
  const double height = extent.max.y() - extent.min.y();
  const double max_cells = kMaxCellsPerLane * n + kMaxCellsExtra;
  if (!std::isfinite(width) || !std::isfinite(height) || !std::isfinite(extent_sum)) {
    // Coordinates so far apart that their difference overflows: one cell.
    cell_size_ = std::numeric_limits<double>::infinity();
    grid_nx_ = grid_ny_ = 1;
  } else {
    // A cell about the size of a typical lane keeps both the cells a lane
    // covers and the lanes a cell holds small.
    double cell = extent_sum / n;
    if (!(cell > 0.0)) cell = std::max(width, height) / std::sqrt(static_cast<double>(n));
    if (!(cell > 0.0)) cell = 1.0;  // every lane is the same single point
    auto cells_along = [&](double length) { return std::floor(length / cell) + 1.0; };
    while (cells_along(width) * cells_along(height) > max_cells) cell *= 2.0;
    cell_size_ = cell;
    grid_nx_ = static_cast<int>(cells_along(width));
    grid_ny_ = static_cast<int>(cells_along(height));
  }

  // Counting sort of (cell, lane) pairs; lanes within a cell stay in index order.
  const int num_cells = grid_nx_ * grid_ny_;
  cell_start_.assign(num_cells + 1, 0);
  auto for_each_cell = [&](const Box2d& b, auto&& visit) {
    const int x0 = CellCoordinate(b.min.x(), grid_origin_.x(), cell_size_, grid_nx_);
    const int x1 = CellCoordinate(b.max.x(), grid_origin_.x(), cell_size_, grid_nx_);
    const int y0 = CellCoordinate(b.min.y(), grid_origin_.y(), cell_size_, grid_ny_);
    const int y1 = CellCoordinate(b.max.y(), grid_origin_.y(), cell_size_, grid_ny_);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) visit(y * grid_nx_ + x);
  };
  for (const Box2d& b : lane_boxes_) for_each_cell(b, [&](int c) { ++cell_start_[c + 1]; });
  for (int c = 0; c < num_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_lanes_.resize(cell_start_[num_cells]);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i)
    for_each_cell(lane_boxes_[i], [&](int c) { cell_lanes_[fill[c]++] = i; });
  index_built_ = true;
}

void VectorMap::LanesInBox(const Box2d& box, std::vector<int>* indices) const {
  CHECK(indices != nullptr);
  indices->clear();
  BuildIndex();
  if (lanes_.empty()) return;
  if (std::isnan(box.min.x()) || std::isnan(box.min.y()) || std::isnan(box.max.x()) ||
      std::isnan(box.max.y())) {
    return;  // Intersects() is false for every lane
  }
  // Cell range of the box with its corners ordered, so even an inverted box
  // finds every lane Intersects() accepts (those lanes span the ordered box).
  const double lo_x = std::min(box.min.x(), box.max.x());
  const double hi_x = std::max(box.min.x(), box.max.x());
  const double lo_y = std::min(box.min.y(), box.max.y());
  const double hi_y = std::max(box.min.y(), box.max.y());
  const int qx0 = CellCoordinate(lo_x, grid_origin_.x(), cell_size_, grid_nx_);
  const int qx1 = CellCoordinate(hi_x, grid_origin_.x(), cell_size_, grid_nx_);
  const int qy0 = CellCoordinate(lo_y, grid_origin_.y(), cell_size_, grid_ny_);
  const int qy1 = CellCoordinate(hi_y, grid_origin_.y(), cell_size_, grid_ny_);
  for (int y = qy0; y <= qy1; ++y) {
    for (int x = qx0; x <= qx1; ++x) {
      const int cell = y * grid_nx_ + x;
      for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        const int lane = cell_lanes_[k];
        const Box2d& b = lane_boxes_[lane];
        if (!box.Intersects(b)) continue;
        // Report from the first cell both ranges share, i.e. exactly once.
        const int lx0 = CellCoordinate(b.min.x(), grid_origin_.x(), cell_size_, grid_nx_);
        const int ly0 = CellCoordinate(b.min.y(), grid_origin_.y(), cell_size_, grid_ny_);
        if (x == std::max(lx0, qx0) && y == std::max(ly0, qy0)) indices->push_back(lane);
      }
    }
  }
  std::sort(indices->begin(), indices->end());
}

}  // namespace ssli::io
