"""Test support: an independent oracle (residuals, DOF by Jacobian rank) and a generator of
random RAPT assemblies built from known poses. Shares no code with rapt.algebra/rapt.solve."""
