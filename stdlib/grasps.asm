// std::grasps
