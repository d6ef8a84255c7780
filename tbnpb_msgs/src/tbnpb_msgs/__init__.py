"""tbnpb's messages, services and actions (generated into the msg, srv subpackages), and
grasp_label, the format of the grasp labels they carry."""
