// std::cells
