// A grasp that gives `cost` twice (an edit that added the new value without removing
// the old one). The second is labelled, the first shown.
use std::tools::press

grasp push: top {
    tool press
    cost 10
    fallback
    cost 5
}
