// std::tools
