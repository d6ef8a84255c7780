"""The paper's experiments on the simulated robot: `rosrun launch_scripts experiment NAME`."""
