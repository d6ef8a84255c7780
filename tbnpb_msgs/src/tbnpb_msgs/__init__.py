"""tbnpb's messages, services and actions (generated into the msg, srv subpackages), and
goal_client, a client for the actions that never loses a result, and diagnostics_reader, the tests'
reader of /diagnostics."""
