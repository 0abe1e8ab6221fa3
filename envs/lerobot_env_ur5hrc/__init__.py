"""MuJoCo UR5 human-robot collaboration simulator (LeRobot env plugin)."""
