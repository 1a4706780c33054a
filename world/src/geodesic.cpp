#include "pursuit/world/geodesic.hpp"

#include <algorithm>
#include <cassert>

#include "target_search.hpp"

namespace pursuit::world {

using detail::TargetSearch;

GeodesicDistances::GeodesicDistances(const Grid& grid, std::size_t max_targets, std::size_t budget_bytes)
    : grid_(grid),
      padded_(std::make_unique<detail::PaddedGrid>()),
      max_targets_(max_targets),
      budget_(budget_bytes),
      search_of_(static_cast<std::size_t>(grid.cellCount()), -1) {
  const int w = grid.width(), h = grid.height();
  padded_->width = w;
  padded_->stride = w + 2;
  padded_->blocked.assign(static_cast<std::size_t>(w + 2) * (h + 2), 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) padded_->blocked[padded_->index(x, y)] = grid.isObstacle({x, y}) ? 1 : 0;
}

GeodesicDistances::~GeodesicDistances() = default;

int GeodesicDistances::distance(Cell from, Cell to) {
  if (grid_.isObstacle(from) || grid_.isObstacle(to)) return kUnreachable;
  if (complete_) {
    const std::uint16_t d = (*fields_[grid_.index(to)])[grid_.index(from)];
    return d == kNone ? kUnreachable : d;
  }
  if (component(from) != component(to)) return kUnreachable;  // a search would cover all of `to`'s part
  const int target = grid_.index(to);
  TargetSearch& search = searchTo(target);
  const std::size_t before = search.bytes();
  const std::uint32_t d = search.distanceFrom(*padded_, padded_->index(from.x, from.y));
  bytes_ = bytes_ - before + search.bytes();
  while (bytes_ > budget_ && live_ > 1) evictOne(search_of_[target]);
  return d == TargetSearch::kUnknown ? kUnreachable : static_cast<int>(d);
}

TargetSearch& GeodesicDistances::searchTo(int target) {
  if (const std::int32_t s = search_of_[target]; s >= 0) {
    touch(s);
    return *searches_[s];
  }
  if (max_targets_ > 0 && live_ >= max_targets_) evictOne(-1);
  std::int32_t s = -1;
  if (!free_.empty()) {
    s = free_.back();
    free_.pop_back();
  } else {
    s = static_cast<std::int32_t>(searches_.size());
    searches_.push_back(std::make_unique<TargetSearch>());
    prev_.push_back(-1);
    next_.push_back(-1);
  }
  const Cell c = grid_.cellAt(target);
  searches_[s]->reset(*padded_, padded_->index(c.x, c.y));
  search_of_[target] = s;
  ++live_;
  bytes_ += searches_[s]->bytes();
  prev_[s] = -1;
  next_[s] = newest_;
  if (newest_ >= 0) prev_[newest_] = s;
  newest_ = s;
  if (oldest_ < 0) oldest_ = s;
  return *searches_[s];
}

void GeodesicDistances::touch(int s) {
  if (s == newest_) return;
  // Unlink, then make it the newest.
  if (prev_[s] >= 0) next_[prev_[s]] = next_[s];
  if (next_[s] >= 0) prev_[next_[s]] = prev_[s];
  if (oldest_ == s) oldest_ = prev_[s];
  prev_[s] = -1;
  next_[s] = newest_;
  prev_[newest_] = s;
  newest_ = s;
}

void GeodesicDistances::evictOne(int keep) {
  std::int32_t s = oldest_;
  if (s == keep) s = prev_[s];
  if (s < 0) return;
  if (prev_[s] >= 0) next_[prev_[s]] = next_[s];
  if (next_[s] >= 0) prev_[next_[s]] = prev_[s];
  if (oldest_ == s) oldest_ = prev_[s];
  if (newest_ == s) newest_ = next_[s];
  const int t = searches_[s]->target();
  search_of_[grid_.index({t % padded_->stride - 1, t / padded_->stride - 1})] = -1;
  bytes_ -= searches_[s]->bytes();
  --live_;
  // A search that grew large gives its memory back; the others keep theirs for the next target.
  if (searches_[s]->bytes() > budget_ / 16) searches_[s] = std::make_unique<TargetSearch>();
  free_.push_back(s);
}

int GeodesicDistances::component(Cell c) {
  if (!grid_.inside(c)) return -1;
  if (component_.empty()) {  // breadth-first labelling of the free cells, part after part
    component_.assign(static_cast<std::size_t>(grid_.cellCount()), -2);
    std::vector<int> queue;
    int label = 0;
    for (int start = 0; start < grid_.cellCount(); ++start) {
      if (component_[start] != -2) continue;
      if (grid_.isObstacle(grid_.cellAt(start))) {
        component_[start] = -1;
        continue;
      }
      component_[start] = label;
      queue.assign(1, start);
      for (std::size_t head = 0; head < queue.size(); ++head)
        for (Cell n : neighbours(grid_.cellAt(queue[head])))
          if (!grid_.isObstacle(n) && component_[grid_.index(n)] == -2) {
            component_[grid_.index(n)] = label;
            queue.push_back(grid_.index(n));
          }
      ++label;
    }
  }
  return component_[grid_.index(c)];
}

const std::vector<std::uint16_t>& GeodesicDistances::fieldTo(Cell target) {
  assert(grid_.inside(target));
  if (complete_) return *fields_[grid_.index(target)];
  computeField(target, scratch_field_);
  return scratch_field_;
}

void GeodesicDistances::precomputeAll() {
  if (grid_.cellCount() >= kNone || complete_) return;
  fields_.resize(static_cast<std::size_t>(grid_.cellCount()));
  for (int i = 0; i < grid_.cellCount(); ++i) {
    if (grid_.isObstacle(grid_.cellAt(i))) continue;
    fields_[i] = std::make_unique<std::vector<std::uint16_t>>();
    computeField(grid_.cellAt(i), *fields_[i]);
  }
  for (auto& f : fields_)  // an obstacle's field: unreachable everywhere
    if (!f)
      f = std::make_unique<std::vector<std::uint16_t>>(static_cast<std::size_t>(grid_.cellCount()), kNone);
  complete_ = true;
}

void GeodesicDistances::computeField(Cell target, std::vector<std::uint16_t>& field) {
  assert(grid_.cellCount() < kNone);
  const int w = grid_.width(), h = grid_.height(), stride = padded_->stride;
  field.assign(static_cast<std::size_t>(grid_.cellCount()), kNone);
  if (grid_.isObstacle(target)) return;
  std::vector<std::uint16_t> dist(padded_->blocked.size(), kNone);
  std::vector<int> queue(static_cast<std::size_t>(grid_.cellCount()));
  const int offsets[4] = {-stride, 1, stride, -1};
  std::size_t head = 0, tail = 0;
  const int start = padded_->index(target.x, target.y);
  dist[start] = 0;
  queue[tail++] = start;
  while (head < tail) {
    const int c = queue[head++];
    const auto next = static_cast<std::uint16_t>(dist[c] + 1);
    for (int off : offsets) {
      const int n = c + off;
      if (padded_->blocked[n] || dist[n] != kNone) continue;
      dist[n] = next;
      queue[tail++] = n;
    }
  }
  for (int y = 0; y < h; ++y)
    std::copy_n(dist.begin() + (y + 1) * stride + 1, w, field.begin() + static_cast<std::ptrdiff_t>(y) * w);
}

}  // namespace pursuit::world
