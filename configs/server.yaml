# densegrasp serve: the ROS 2 pick action server (docs/ros2.md).
node:
  name: densegrasp
  namespace: /
  action: /densegrasp/pick
ros:
  # The peers' ROS 2 distro; must match the cargo feature of the build (jazzy default, humble).
  distro: jazzy
  # How the action's services are carried on DDS. auto: each request in its own RMW's convention
  # (rmw_fastrtps_cpp and rmw_cyclonedds_cpp clients side by side); enhanced (Fast DDS),
  # cyclone (rmw_cyclonedds_cpp) or basic (RPC-over-DDS basic): only that one.
  service_mapping: auto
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
  result_timeout: 900.0       # seconds a result is kept after its goal ended (ROS 2's default)
frames:
  camera: head_rgbd_sensor_rgb_frame
world:
  # sim: the simulated table of sim-harness (head camera, planner, execution and judge);
  # topics: a real camera's topics in, estimated poses and the planned motion out.
  mode: sim
  seed: 4                     # table configurations derive from it; the next when one is cleared
  poses: oracle               # oracle (true poses) | noisy (protocol's `noise`) | densefusion
  models: models/default      # DenseFusion model folder (poses: densefusion)
  protocol: configs/protocol.yaml  # camera, objects, table, sensor, posture, planner, judge
  pose_topic: /densegrasp/object_poses  # every estimated pose of each look (PoseStamped)
  # topics mode instead (relative paths from the working directory):
  # mode: topics
  # rgb: /head_rgbd_sensor/rgb/image_rect_color
  # depth: /head_rgbd_sensor/depth_registered/image_rect_raw
  # camera_info: /head_rgbd_sensor/rgb/camera_info
  # trajectory: /densegrasp/trajectory
  # poses: /densegrasp/poses
  # depth_unit_16uc1: 0.001
  # models: models/default
  # protocol: configs/protocol.yaml  # observe_joints = the posture the camera looks from
