// Two `plan` blocks in one file: a file has at most one.
plan {
    sequencer greedy
}

plan {
    sequencer exact(budget: 2 s)
}
