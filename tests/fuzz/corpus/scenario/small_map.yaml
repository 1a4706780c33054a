name: small
grid:
  width: 5
  height: 4
  map: |
    .....
    .#.#.
    .....
    ..#..
pursuers:
  - {id: 0, x: 0, y: 0}
  - {id: 1, x: 4, y: 0}
evaders:
  - {id: 10, x: 2, y: 2, required: 2, policy: random}
coalition: {method: agr}
planner: {kind: shortest}
episodes: {max_ticks: 50, life: 10}
