// The terminal face's grid: blocks of grid cells (or single cells) reduced to one glyph each, then laid out
// at the layout's cell width.
#include "terminal_grid.hpp"

#include <algorithm>

namespace pursuit::view::term {

namespace {

// The grid reduced to the layout's blocks of cells, one glyph each.
class Blocks {
 public:
  Blocks(const RunInfo& run, const Layout& l)
      : run_(run),
        l_(l),
        cols_(l.blockCols()),
        rows_(l.grid_rows),
        glyphs_(static_cast<std::size_t>(cols_ * rows_)) {}

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  const Glyph& at(int bx, int by) const { return glyphs_[index(bx, by)]; }

  // A wall where at least half the block's cells are obstacles, part wall where some are.
  void addWalls() {
    std::vector<int> cells(glyphs_.size()), walls(glyphs_.size());
    for (int y = 0; y < run_.height; ++y)
      for (int x = 0; x < run_.width; ++x) {
        const std::size_t i = index(l_.blockOfX(x), l_.blockOfY(y));
        ++cells[i];
        walls[i] += run_.cells[static_cast<std::size_t>(y * run_.width + x)] != 0;
      }
    for (std::size_t i = 0; i < glyphs_.size(); ++i) {
      if (walls[i] > 0 && 2 * walls[i] >= cells[i])
        glyphs_[i] = {'#', Mark::kWall, -1};
      else if (walls[i] > 0)
        glyphs_[i] = {'+', Mark::kPartWall, -1};
    }
  }
  // The glyph at grid cell (x, y), unless its block already shows something of higher precedence.
  void putAt(int x, int y, Glyph g) {
    if (x < 0 || y < 0 || x >= run_.width || y >= run_.height) return;
    Glyph& cell = glyphs_[index(l_.blockOfX(x), l_.blockOfY(y))];
    if (g.mark > cell.mark) cell = g;
  }

 private:
  std::size_t index(int bx, int by) const { return static_cast<std::size_t>(by * cols_ + bx); }

  const RunInfo& run_;
  const Layout& l_;
  int cols_, rows_;
  std::vector<Glyph> glyphs_;
};

Glyph agentGlyph(const Pose& a, const Palette& palette) {
  if (a.role == 1) {
    const int k = palette.indexOf(a.id);
    return {k >= 0 ? Palette::evaderLetter(k) : 'E', Mark::kEvader, k};
  }
  const int k = palette.indexOf(a.group);
  if (k < 0) return {'p', Mark::kSpare, -1};
  return {Palette::pursuerLetter(k), Mark::kPursuer, k};
}

// Trails (every kept position but the latest, which is the agent), captures, then the agents.
void addRun(Blocks& blocks, const RunModel& model, const Palette& palette) {
  std::map<std::uint32_t, const Pose*> pose_of;
  if (model.state())
    for (const Pose& a : model.state()->agents) pose_of[a.id] = &a;
  for (const auto& [id, trail] : model.trails()) {
    auto pose = pose_of.find(id);
    const int colour = pose == pose_of.end() ? -1 : agentGlyph(*pose->second, palette).colour;
    for (std::size_t i = 0; i + 1 < trail.size(); ++i)
      blocks.putAt(trail[i].first, trail[i].second, {'.', Mark::kTrail, colour});
  }
  for (const Capture& c : model.captures())
    blocks.putAt(c.x, c.y, {'x', Mark::kCapture, palette.indexOf(c.evader)});
  for (const auto& [id, pose] : pose_of) blocks.putAt(pose->x, pose->y, agentGlyph(*pose, palette));
}

}  // namespace

void Palette::learn(const RunModel& model) {
  const std::optional<std::uint64_t> run_id =
      model.run() ? std::optional<std::uint64_t>(model.run()->run_id) : std::nullopt;
  if (run_id != run_id_) {
    run_id_ = run_id;
    order_.clear();
    index_.clear();
  }
  std::vector<std::uint32_t> seen;
  if (model.state())
    for (const Pose& a : model.state()->agents) {
      if (a.role == 1) seen.push_back(a.id);
      if (a.role == 0 && a.group >= 0) seen.push_back(static_cast<std::uint32_t>(a.group));
    }
  for (const Capture& c : model.captures()) seen.push_back(c.evader);
  std::sort(seen.begin(), seen.end());
  for (std::uint32_t id : seen)
    if (index_.emplace(id, static_cast<int>(order_.size())).second) order_.push_back(id);
}

int Palette::indexOf(std::int64_t evader) const {
  if (evader < 0) return -1;
  auto it = index_.find(static_cast<std::uint32_t>(evader));
  return it == index_.end() ? -1 : it->second;
}

std::vector<Glyph> gridGlyphs(const RunModel& model, const Palette& palette, const Layout& l) {
  if (l.too_small || !model.run() || l.map_w <= 0 || l.map_h <= 0) return {};
  const RunInfo& run = *model.run();
  if (run.width != l.map_w || run.height != l.map_h) return {};
  if (run.cells.size() != static_cast<std::size_t>(run.width) * static_cast<std::size_t>(run.height))
    return {};
  Blocks blocks(run, l);
  blocks.addWalls();
  addRun(blocks, model, palette);
  std::vector<Glyph> screen(static_cast<std::size_t>(l.grid_cols * l.grid_rows));
  for (int by = 0; by < blocks.rows(); ++by)
    for (int bx = 0; bx < blocks.cols(); ++bx) {
      const Glyph& g = blocks.at(bx, by);
      for (int i = 0; i < l.cell_w; ++i) {
        Glyph& cell = screen[static_cast<std::size_t>(by * l.grid_cols + bx * l.cell_w + i)];
        cell = g;
        if (i > 0 && g.mark != Mark::kWall && g.mark != Mark::kPartWall) cell.ch = ' ';  // "a " beside, "##"
      }
    }
  return screen;
}

}  // namespace pursuit::view::term
