# One robot's parameters for cuvtrack_node (loaded by launch/robot.launch into the node's
# private namespace). The team-wide values live in the team file (`cuv team`), the same file
# on every robot; what differs between robots lives here.
robot_id: 0
team: /etc/cuvtrack/team.json   # the team file every robot of the team shares
lidar: lds01                    # lds01 (older Burgers) or lds02
deadline_fraction: 0.8          # an unfinished epoch ends degraded at t0 + (k + 0.8) dt
epoch_origin: 0.0               # t0 in s of ROS (wall) time: the same on every robot (chrony keeps the clocks together)
max_pose_age: 0.5               # s: an older amcl_pose is not used for a tick
record: true                    # the flight recorder, for `cuv replay`
record_part_bytes: 8388608
record_max_bytes: 67108864
