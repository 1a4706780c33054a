# The experiment of the paper (Souidi et al., section 5): an 80x80 grid with static obstacles (walls and
# blocks, 340 of the 6400 cells: 5.3 %), ten pursuers and two evaders that each need four pursuers. Every episode
# starts from the same cells ("the same initial conditions"); `--spawn random` draws them instead.
name: paper
seed: 7
grid:
  width: 80
  height: 80
  obstacles:
    # walls
    - {x: 24, y: 8, w: 1, h: 20}
    - {x: 40, y: 54, w: 25, h: 1}
    - {x: 64, y: 18, w: 1, h: 25}
    - {x: 8, y: 62, w: 20, h: 1}
    - {x: 28, y: 32, w: 15, h: 1}
    # blocks
    - {x: 8, y: 8, w: 4, h: 4}
    - {x: 48, y: 30, w: 5, h: 5}
    - {x: 22, y: 45, w: 6, h: 4}
    - {x: 70, y: 62, w: 5, h: 5}
    - {x: 34, y: 12, w: 6, h: 6}
    - {x: 72, y: 30, w: 4, h: 6}
    - {x: 10, y: 35, w: 5, h: 5}
    - {x: 52, y: 66, w: 6, h: 6}
    - {x: 55, y: 5, w: 8, h: 3}
pursuers:
  - {id: 0, x: 2, y: 3}
  - {id: 1, x: 10, y: 70}
  - {id: 2, x: 40, y: 40}
  - {id: 3, x: 79, y: 0}
  - {id: 4, x: 20, y: 20}
  - {id: 5, x: 60, y: 15}
  - {id: 6, x: 33, y: 61}
  - {id: 7, x: 70, y: 70}
  - {id: 8, x: 5, y: 45}
  - {id: 9, x: 50, y: 50}
evaders:
  - {id: 100, x: 15, y: 15, required: 4, policy: "flee:0.8"}
  - {id: 101, x: 65, y: 60, required: 4, policy: "flee:0.8"}
coalition:
  method: yamam
  solver: exact
  weights: {omega: 1, dist: 1, tying: 1}
  tying: {y1: 0.1, y2: 0.3}
planner:
  kind: qlearning
  alpha: 0.1
  gamma: 0.9
  experience: peers  # learns from every pursuer's moves in the world state, not only its own
  epsilon: {start: 0.05, end: 0.0, decay: 0.5}  # starts from the shortest path's values (start: shortest)
episodes:
  max_ticks: 1000
  life: 300
