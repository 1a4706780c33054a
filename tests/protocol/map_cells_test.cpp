// The map's cells on the wire (protocol/map_cells.hpp): the bit order of the packed form, its round trip,
// which member a map of each size fills, and every combination of the two members a reader refuses.
#include "pursuit/protocol/map_cells.hpp"

#include <gtest/gtest.h>

#include "pursuit/protocol/messages.hpp"
#include "pursuit/world/scenario.hpp"

namespace pursuit::protocol {
namespace {

static_assert(world::kMaxGridCells == bounds::kMapCells, "a scenario's grid is the wire's largest map");
static_assert(world::kMaxGridSide == bounds::kMapSide, "a scenario's side is the wire's longest side");
static_assert(bounds::kCellsPacked * 8 == bounds::kMapCells, "cells_packed holds the largest map");

// A pattern that is neither periodic in 8 nor in a row's width.
std::vector<std::uint8_t> pattern(std::size_t n) {
  std::vector<std::uint8_t> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = (i * 2654435761u >> 7) % 3 == 0;
  return cells;
}

void expectFault(const CellsFromWire& got, const std::string& part) {
  EXPECT_TRUE(got.cells.empty());
  EXPECT_NE(got.fault.find(part), std::string::npos) << "fault: '" << got.fault << "', wanted " << part;
}

TEST(MapCells, PackedCellsAreBitsLsbFirstRowMajor) {
  EXPECT_TRUE(packCells({}).empty());
  EXPECT_EQ(packCells(std::vector<std::uint8_t>{0}), (std::vector<std::uint8_t>{0x00}));
  EXPECT_EQ(packCells(std::vector<std::uint8_t>{1}), (std::vector<std::uint8_t>{0x01}));
  // cells 0, 7 and 9: bit 0 and bit 7 of byte 0, bit 1 of byte 1; any nonzero cell is an obstacle
  const std::vector<std::uint8_t> cells{1, 0, 0, 0, 0, 0, 0, 5, 0, 1};
  EXPECT_EQ(packCells(cells), (std::vector<std::uint8_t>{0x81, 0x02}));
  EXPECT_EQ(unpackCells(std::vector<std::uint8_t>{0x81, 0x02}, 10),
            (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 0, 0, 1, 0, 1}));
  EXPECT_TRUE(unpackCells({}, 0).empty());
}

TEST(MapCells, PackThenUnpackGivesTheCellsBack) {
  for (std::size_t n : {1u, 7u, 8u, 9u, 65536u, 65537u, 1048575u, 1048576u}) {
    const auto cells = pattern(n);
    const auto packed = packCells(cells);
    ASSERT_EQ(packed.size(), (n + 7) / 8) << n;
    EXPECT_EQ(unpackCells(packed, n), cells) << n;
  }
}

TEST(MapCells, UpTo65536CellsTravelPlainBeyondOnlyPacked) {
  auto wire = cellsToWire(pattern(1));
  EXPECT_EQ(wire.cells, pattern(1));
  EXPECT_TRUE(wire.cells_packed.empty());
  wire = cellsToWire(pattern(256 * 256));
  EXPECT_EQ(wire.cells.size(), 65536u);
  EXPECT_TRUE(wire.cells_packed.empty());
  wire = cellsToWire(pattern(257 * 256));
  EXPECT_TRUE(wire.cells.empty());
  EXPECT_EQ(wire.cells_packed, packCells(pattern(257 * 256)));
  wire = cellsToWire(pattern(1024 * 1024));
  EXPECT_TRUE(wire.cells.empty());
  EXPECT_EQ(wire.cells_packed.size(), bounds::kCellsPacked);
}

TEST(MapCells, EitherFormReadsBackAsPlainCells) {
  for (auto [w, h] : {std::pair{1, 1}, {256, 256}, {257, 256}, {1023, 1025}, {1024, 1024}, {32768, 32}}) {
    const auto cells = pattern(static_cast<std::size_t>(w) * h);
    const auto wire = cellsToWire(cells);
    const auto back = cellsFromWire(w, h, wire.cells, wire.cells_packed);
    EXPECT_EQ(back.fault, "") << w << "x" << h;
    EXPECT_EQ(back.cells, cells) << w << "x" << h;
  }
}

TEST(MapCells, EveryOtherFormIsRefusedWithItsReason) {
  const auto small = pattern(256 * 256), big = pattern(257 * 256);
  const auto small_packed = packCells(small), big_packed = packCells(big);
  // a small map with a packed member, alone or beside its plain cells
  expectFault(cellsFromWire(256, 256, {}, small_packed), "GridMap.cells_packed has 8192 bytes");
  expectFault(cellsFromWire(256, 256, small, small_packed), "travel plain in GridMap.cells");
  // a big map with plain cells, alone or beside its packed cells
  expectFault(cellsFromWire(257, 256, big, {}), "GridMap.cells has 65792 bytes");
  expectFault(cellsFromWire(257, 256, big, big_packed), "in GridMap.cells_packed only");
  // a big map with neither, or packed cells of another size
  expectFault(cellsFromWire(257, 256, {}, {}), "GridMap.cells_packed has 0 bytes for a 257x256 grid");
  auto short_packed = big_packed;
  short_packed.pop_back();
  expectFault(cellsFromWire(257, 256, {}, short_packed), "8223 bytes for a 257x256 grid (8224 expected)");
  auto long_packed = big_packed;
  long_packed.push_back(0);
  expectFault(cellsFromWire(257, 256, {}, long_packed), "8225 bytes");
  // bits past the last cell (1023x1025 = 1048575 cells: the last byte holds 7)
  auto odd = packCells(pattern(1023 * 1025));
  EXPECT_EQ(cellsFromWire(1023, 1025, {}, odd).fault, "");
  odd.back() |= 0x80;
  expectFault(cellsFromWire(1023, 1025, {}, odd), "bits set past the last cell");
  // over the bound: one row more than 1024x1024
  expectFault(cellsFromWire(1024, 1025, {}, packCells(pattern(1024 * 1025))), "over the bound of 1048576");
}

TEST(MapCells, ASmallMapsPlainCellsPassAsTheyAreForWellFormedToJudge) {
  // Their count and values are the map's own rules (dds::wellFormed), the same as for a map made here.
  const auto got = cellsFromWire(3, 2, std::vector<std::uint8_t>{0, 2, 0}, {});
  EXPECT_EQ(got.fault, "");
  EXPECT_EQ(got.cells, (std::vector<std::uint8_t>{0, 2, 0}));
  EXPECT_EQ(cellsFromWire(0, 5, {}, {}).fault, "");  // an empty grid: wellFormed refuses its size
}

}  // namespace
}  // namespace pursuit::protocol
