"""The command-line tools of launch_scripts (their scripts/ are entry points)."""
