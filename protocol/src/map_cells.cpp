#include "pursuit/protocol/map_cells.hpp"

#include <cassert>

#include "pursuit/protocol/messages.hpp"

namespace pursuit::protocol {

std::vector<std::uint8_t> packCells(std::span<const std::uint8_t> cells) {
  std::vector<std::uint8_t> packed((cells.size() + 7) / 8, 0);
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells[i] != 0) packed[i / 8] |= static_cast<std::uint8_t>(1u << (i % 8));
  return packed;
}

std::vector<std::uint8_t> unpackCells(std::span<const std::uint8_t> packed, std::size_t count) {
  assert(count <= packed.size() * 8);
  std::vector<std::uint8_t> cells(count);
  for (std::size_t i = 0; i < count; ++i) cells[i] = (packed[i / 8] >> (i % 8)) & 1u;
  return cells;
}

WireCells cellsToWire(const std::vector<std::uint8_t>& cells) {
  if (cells.size() <= bounds::kPlainCells) return {cells, {}};
  return {{}, packCells(cells)};
}

namespace {

std::string sizeOf(std::uint16_t width, std::uint16_t height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// The reason a big map's packed member is refused, or empty.
std::string packedFault(std::size_t n, const std::string& grid, std::span<const std::uint8_t> packed) {
  const std::size_t want = (n + 7) / 8;
  if (packed.size() != want)
    return "GridMap.cells_packed has " + std::to_string(packed.size()) + " bytes for a " + grid + " grid (" +
           std::to_string(want) + " expected)";
  if (n % 8 != 0 && (packed.back() >> (n % 8)) != 0)
    return "GridMap.cells_packed has bits set past the last cell of a " + grid + " grid";
  return {};
}

}  // namespace

CellsFromWire cellsFromWire(std::uint16_t width, std::uint16_t height, std::span<const std::uint8_t> cells,
                            std::span<const std::uint8_t> cells_packed) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  const std::string grid = sizeOf(width, height);
  if (n > bounds::kMapCells)
    return {{},
            "GridMap is " + grid + ": " + std::to_string(n) + " cells, over the bound of " +
                std::to_string(bounds::kMapCells)};
  if (n <= bounds::kPlainCells) {
    if (!cells_packed.empty())
      return {{},
              "GridMap.cells_packed has " + std::to_string(cells_packed.size()) + " bytes for a " + grid +
                  " grid, whose cells travel plain in GridMap.cells (at most " +
                  std::to_string(bounds::kPlainCells) + " cells)"};
    return {{cells.begin(), cells.end()}, {}};  // its size is checked by wellFormed
  }
  if (!cells.empty())
    return {{},
            "GridMap.cells has " + std::to_string(cells.size()) + " bytes for a " + grid +
                " grid, whose cells travel in GridMap.cells_packed only (over " +
                std::to_string(bounds::kPlainCells) + " cells)"};
  if (std::string why = packedFault(n, grid, cells_packed); !why.empty()) return {{}, std::move(why)};
  return {unpackCells(cells_packed, n), {}};
}

}  // namespace pursuit::protocol
