// A misspelt property (`shpe`) in a part. One error with a suggestion, and no second
// error saying that the part has no `shape`.
part peg {
    shpe cylinder(radius: 4 mm, height: 20 mm)
}
