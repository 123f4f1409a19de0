hrom_add_test(test_core
  test_kinematics.cpp
  test_ground.cpp
  test_thrusters.cpp
  test_dynamics.cpp
  test_state_trig.cpp)
