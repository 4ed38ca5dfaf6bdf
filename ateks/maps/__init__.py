"""Maps from elsewhere (ROS map_server) turned into ATEKS worlds."""
