"""IDAGC policy plugin for LeRobot."""
