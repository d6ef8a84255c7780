"""The rospy nodes of launch_scripts (their scripts/ are entry points)."""
