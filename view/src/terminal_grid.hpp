// The terminal face's grid as screen cells: what each cell shows (a letter and what it stands for), from
// the model and the layout. The letters say everything without colours: evader k 'A'+k, its pursuers
// 'a'+k, a spare pursuer 'p', a wall '#', a cell block partly wall '+', a capture 'x', a trail '.'. Pure;
// any thread.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "pursuit/view/run_model.hpp"
#include "terminal_layout.hpp"

namespace pursuit::view::term {

// The run's evaders, each with its letter and colour (its index): in the order first seen, ascending
// among those seen together, so that a letter keeps its evader for the whole run.
class Palette {
 public:
  void learn(const RunModel& model);  // the evaders of the latest state, groups and captures; a new run: anew
  int indexOf(std::int64_t evader) const;  // -1 for none (a spare pursuer's group) or an unknown id
  const std::vector<std::uint32_t>& evaders() const { return order_; }

  static char evaderLetter(int index) { return static_cast<char>('A' + index % 26); }
  static char pursuerLetter(int index) { return static_cast<char>('a' + index % 26); }

 private:
  std::optional<std::uint64_t> run_id_;
  std::vector<std::uint32_t> order_;
  std::map<std::uint32_t, int> index_;
};

// What a screen cell stands for, in the order of precedence when several things share a block of cells.
enum class Mark : std::uint8_t { kFree, kPartWall, kWall, kTrail, kCapture, kSpare, kPursuer, kEvader };

struct Glyph {
  char ch = ' ';
  Mark mark = Mark::kFree;
  int colour = -1;  // the evader's palette index (an evader, its pursuers, their trails), -1 none
};

// The grid's l.grid_rows × l.grid_cols screen cells, row-major (none without a run or when too small).
std::vector<Glyph> gridGlyphs(const RunModel& model, const Palette& palette, const Layout& l);

}  // namespace pursuit::view::term
