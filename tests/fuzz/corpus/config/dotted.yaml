ground.stiffness: 6000
sim.dt: 5e-5
