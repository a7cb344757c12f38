// std::robots
