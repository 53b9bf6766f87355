cmake_minimum_required(VERSION 3.8)
project(densegrasp_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(unique_identifier_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/PickAttempt.msg"
  "msg/StageTimings.msg"
  "msg/GoalRejection.msg"
  "action/Pick.action"
  DEPENDENCIES geometry_msgs unique_identifier_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
