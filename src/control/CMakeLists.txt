target_sources(hrom PRIVATE pd_thrust.cpp)
