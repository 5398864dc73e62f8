"""Design tools (no rclpy): cushion characterisation, calibration, scatter, optimisation.

Every design loop reaches the solver through one small interface, :mod:`.evaluation`
(scenario name or path + ``PATH=VALUE`` overrides -> the run's channels and criteria), and
spreads its evaluations through :mod:`.parallel` (Dask ``distributed``)."""
