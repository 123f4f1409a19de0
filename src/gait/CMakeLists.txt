target_sources(hrom PRIVATE trot_gait.cpp)
