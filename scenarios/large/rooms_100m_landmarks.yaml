# rooms_100m with Improved A*'s ALT heuristic (planner.sdm.landmarks): 8 landmarks, built once
# for the map (1.8 s here) and shared by every planner on it, cut a query on this 4 M-cell
# floor about tenfold (docs/experiments/benchmarks.md, "Large maps"). The paths differ a little
# from the octile heuristic's, because w = 1.5 > 1.
base: rooms_100m.yaml
name: rooms_100m_landmarks
description: rooms_100m, planned with 8 ALT landmarks.
planner:
  sdm:
    landmarks: 8
