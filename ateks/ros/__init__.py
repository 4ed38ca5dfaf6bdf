"""ROS 2 at the edge: runs written as rosbag2 (MCAP) and recorded bags replayed through the chart.

``rosbags`` (pure Python, the ``ros`` extra) reads and writes the bags; no ROS install is needed.
The runner, the perception and the behaviors never see a message: :mod:`ateks.ros.bag_out` turns
each tick into messages, :mod:`ateks.ros.replay` turns messages into the plant readings a run
would have had.
"""
