"""What the stack's Python tools and tests share: goal_client (an action client that never loses a
result), diagnostics_reader (/diagnostics by key), lock_step (the experiment's side of lock step)."""
