// std::lego
