# densegrasp serve: the ROS 2 pick action server (docs/ros2.md).
node:
  name: densegrasp
  namespace: /
  action: /densegrasp/pick
ros:
  # The peers' ROS 2 distro; must match the cargo feature of the build (jazzy default, humble).
  distro: jazzy
  # enhanced: Fast DDS (ROS 2 default RMW); cyclone: rmw_cyclonedds_cpp; basic: RPC-over-DDS basic.
  service_mapping: enhanced
  # DDS domain; leave out to use ROS_DOMAIN_ID (else 0).
  # domain_id: 0
goals:
  # reject: a goal arriving while one runs is rejected with ERROR_BUSY; queue: it waits.
  busy_policy: reject
  queue_capacity: 4
  default_attempts: 3
  max_attempts: 12
  default_time_limit: 60.0
  max_time_limit: 600.0
  result_wait: 30.0
frames:
  camera: head_rgbd_sensor_rgb_frame
world:
  mode: sim
  seed: 1
