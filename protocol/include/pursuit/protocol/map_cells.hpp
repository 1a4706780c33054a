// The map's cells on the wire (idl/pursuit.idl, GridMap.cells and GridMap.cells_packed), the one pack/unpack
// pair that both DDS backends and the view's CDR codec use. Pure functions; any thread.
//
// The rule, for a map of n = width × height cells (1 ≤ n ≤ bounds::kMapCells):
//  * n ≤ bounds::kPlainCells (65,536): `cells` holds the n plain bytes (0 free, 1 obstacle), row-major, and
//    `cells_packed` is empty; tools that know only `cells` still read such maps.
//  * n > bounds::kPlainCells: `cells` is empty and `cells_packed` holds ceil(n / 8) bytes, cell i being bit
//    i % 8 (LSB first) of byte i / 8, the bits past cell n − 1 zero.
// A reader accepts exactly that form and refuses every other (both members filled, both empty, the wrong
// member for the size, a size that disagrees with width × height, bits set past the last cell): one map,
// one encoding. Inside the program GridMapMsg.cells always holds the n plain bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace pursuit::protocol {

// ceil(cells.size() / 8) bytes; a nonzero cell is an obstacle.
std::vector<std::uint8_t> packCells(std::span<const std::uint8_t> cells);
// The first `count` cells of `packed` as 0/1 bytes; count must not pass 8 × packed.size().
std::vector<std::uint8_t> unpackCells(std::span<const std::uint8_t> packed, std::size_t count);

// The two wire members of a map's plain cells, by the rule above.
struct WireCells {
  std::vector<std::uint8_t> cells;
  std::vector<std::uint8_t> cells_packed;
};
WireCells cellsToWire(const std::vector<std::uint8_t>& cells);

// The plain cells of a received map, or in `fault` why its two members break the rule (a one-line reason
// naming the member and the sizes). The values of plain cells (0 or 1) are checked by wellFormed.
struct CellsFromWire {
  std::vector<std::uint8_t> cells;
  std::string fault;
};
CellsFromWire cellsFromWire(std::uint16_t width, std::uint16_t height, std::span<const std::uint8_t> cells,
                            std::span<const std::uint8_t> cells_packed);

}  // namespace pursuit::protocol
