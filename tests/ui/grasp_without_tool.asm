// A grasp that does not say which tool performs it.
grasp pinch_front: pinch(y) {
    contact 50 %
    approach -z
}
