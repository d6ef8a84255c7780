"""Python helpers shared by the tbnpb launch scripts, experiment runners and tests."""
