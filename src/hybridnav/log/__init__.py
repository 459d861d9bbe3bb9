"""MCAP logs of robot runs (the ``log`` extra): ROS 2 CDR messages with their definitions
embedded, readable by Foxglove, ``rosbags`` and ``mcap``, written without ROS.

- :class:`~hybridnav.log.mcap_log.McapLog`: write scans, odometry, commands and the
  controller's state, message by message (the ROS 2 node and the simulators use it);
- :func:`~hybridnav.log.from_run.write_scenario_mcap`: the runs of ``hybridnav run``.
"""

from hybridnav.log.mcap_log import TOPICS, McapLog

__all__ = ["TOPICS", "McapLog"]
