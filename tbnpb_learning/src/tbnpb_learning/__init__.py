"""Python helpers of tbnpb_learning."""
