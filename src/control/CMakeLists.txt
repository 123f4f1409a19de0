target_sources(hrom PRIVATE optimal_thrust.cpp pd_thrust.cpp thrust_ocp.cpp)
