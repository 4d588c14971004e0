"""What a ROS user looks at: the live view (a Foxglove WebSocket server) and the Foxglove layout."""
