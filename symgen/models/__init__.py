"""Model builders: each turns a :class:`~symgen.robot.Robot` into programs."""
