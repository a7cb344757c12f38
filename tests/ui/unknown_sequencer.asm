// A misspelt sequencer in the plan (`greedey`): the help suggests `greedy`.
plan {
    sequencer greedey
    objective fallbacks, cost, travel
}
