target_sources(hrom PRIVATE walk.cpp)
