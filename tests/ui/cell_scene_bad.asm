// A cell may take its obstacles from a MoveIt planning scene. A scene with a shape asmc
// cannot check (a cone) is an error naming the object, and so is a scene file that is
// not there.
use std::robots::kr5_sixx
use std::grasps::{pinch_x, pinch_y, top}

cell shelf_cell {
    robot kr5_sixx at (0, 0, 0)
    grasps pinch_x, pinch_y, top
    scene "aux/cone_scene.yaml" at (-500 mm, 0, 0)
    scene "aux/no_such_scene.yaml"
    feeder at (300 mm, -250 mm, 0)
}
