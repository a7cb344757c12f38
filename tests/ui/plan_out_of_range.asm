// Plan settings past their limits: a time budget of 2e19 s (the sequencer counts it in
// nodes, a million per second), a motion timeout that no clock can hold, and a collision
// check every 0.00001 rad, which would take minutes, and no RRT iterations at
// all.
plan {
    sequencer exact(budget: 2e19 s)
    motion rrt_connect(resolution: 1e-5 rad, timeout: 2e19 s, iterations: 0)
}
