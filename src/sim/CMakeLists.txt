target_sources(hrom PRIVATE initial_stance.cpp stable_step.cpp walk.cpp)
