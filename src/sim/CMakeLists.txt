target_sources(hrom PRIVATE initial_stance.cpp walk.cpp)
