// A plan objective that does not exist (`speed`): objectives are fallbacks, cost and
// travel.
plan {
    sequencer greedy
    objective speed
}
