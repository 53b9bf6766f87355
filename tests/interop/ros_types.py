"""The DDS types of densegrasp's pick action, declared here as rosidl maps ROS 2 interfaces.

rosidl turns `pkg/msg/Name` into the IDL struct `pkg::msg::dds_::Name_` (services and actions:
`pkg::srv::dds_::Name_Request_`, `pkg::action::dds_::Name_SendGoal_Request_`, ...), fields in
declaration order with these types: string -> string, bool -> boolean, uint8 -> octet,
T[] -> sequence<T>, T[N] -> T[N]. An action adds `unique_identifier_msgs/UUID goal_id` to the
send-goal request and the feedback message, and `int8 status` to the get-result response.

`rmw_cyclonedds_cpp` writes a service request or reply as a 16-byte header (`uint64` client
id, `int64` sequence number) followed by the message: the `*_Request_` / `*_Response_` types
here carry those two fields first. Nothing here comes from densegrasp's code: the fields follow
ros2/densegrasp_msgs and the ROS 2 interface definitions.
"""

from dataclasses import dataclass

from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float64, int8, int32, int64, sequence, uint8, uint32, uint64

# -- builtin_interfaces, unique_identifier_msgs, std_msgs, geometry_msgs --------------------


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
class UUID(IdlStruct, typename="unique_identifier_msgs::msg::dds_::UUID_"):
    uuid: array[uint8, 16]


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64
    y: float64
    z: float64
    w: float64


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header
    pose: Pose


@dataclass
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose
    covariance: array[float64, 36]


# -- vision_msgs 4 (Humble and later) ----------------------------------------------------------


@dataclass
class ObjectHypothesis(IdlStruct, typename="vision_msgs::msg::dds_::ObjectHypothesis_"):
    class_id: str
    score: float64


@dataclass
class ObjectHypothesisWithPose(
    IdlStruct, typename="vision_msgs::msg::dds_::ObjectHypothesisWithPose_"
):
    hypothesis: ObjectHypothesis
    pose: PoseWithCovariance


@dataclass
class BoundingBox3D(IdlStruct, typename="vision_msgs::msg::dds_::BoundingBox3D_"):
    center: Pose
    size: Vector3


@dataclass
class Detection3D(IdlStruct, typename="vision_msgs::msg::dds_::Detection3D_"):
    header: Header
    results: sequence[ObjectHypothesisWithPose]
    bbox: BoundingBox3D
    id: str


@dataclass
class Detection3DArray(IdlStruct, typename="vision_msgs::msg::dds_::Detection3DArray_"):
    header: Header
    detections: sequence[Detection3D]


# -- action_msgs -------------------------------------------------------------------------------


@dataclass
class GoalInfo(IdlStruct, typename="action_msgs::msg::dds_::GoalInfo_"):
    goal_id: UUID
    stamp: Time


@dataclass
class GoalStatus(IdlStruct, typename="action_msgs::msg::dds_::GoalStatus_"):
    goal_info: GoalInfo
    status: int8


@dataclass
class GoalStatusArray(IdlStruct, typename="action_msgs::msg::dds_::GoalStatusArray_"):
    status_list: sequence[GoalStatus]


@dataclass
class CancelGoalRequest(IdlStruct, typename="action_msgs::srv::dds_::CancelGoal_Request_"):
    client_id: uint64
    sequence_number: int64
    goal_info: GoalInfo


@dataclass
class CancelGoalResponse(IdlStruct, typename="action_msgs::srv::dds_::CancelGoal_Response_"):
    client_id: uint64
    sequence_number: int64
    return_code: int8
    goals_canceling: sequence[GoalInfo]


# -- densegrasp_msgs (ros2/densegrasp_msgs) ---------------------------------------------------


@dataclass
class PickAttempt(IdlStruct, typename="densegrasp_msgs::msg::dds_::PickAttempt_"):
    number: uint32
    success: bool
    failure_code: uint8
    failure_reason: str
    grasp_score: float64


@dataclass
class StageTimings(IdlStruct, typename="densegrasp_msgs::msg::dds_::StageTimings_"):
    perceive: float64
    plan: float64
    execute: float64
    verify: float64
    total: float64


@dataclass
class GoalRejection(IdlStruct, typename="densegrasp_msgs::msg::dds_::GoalRejection_"):
    goal_id: UUID
    error_code: uint8
    reason: str


@dataclass
class PickGoal(IdlStruct, typename="densegrasp_msgs::action::dds_::Pick_Goal_"):
    object_name: str
    max_attempts: uint32
    plan_only: bool
    time_limit: float64


@dataclass
class PickResult(IdlStruct, typename="densegrasp_msgs::action::dds_::Pick_Result_"):
    success: bool
    error_code: uint8
    message: str
    object_name: str
    object_pose: PoseStamped
    object_pose_covariance: array[float64, 36]
    grasp_pose: PoseStamped
    attempts: sequence[PickAttempt]
    timings: StageTimings


@dataclass
class PickFeedback(IdlStruct, typename="densegrasp_msgs::action::dds_::Pick_Feedback_"):
    stage: uint8
    attempt: uint32
    best_score: float64
    elapsed: float64


@dataclass
class PickSendGoalRequest(
    IdlStruct, typename="densegrasp_msgs::action::dds_::Pick_SendGoal_Request_"
):
    client_id: uint64
    sequence_number: int64
    goal_id: UUID
    goal: PickGoal


@dataclass
class PickSendGoalResponse(
    IdlStruct, typename="densegrasp_msgs::action::dds_::Pick_SendGoal_Response_"
):
    client_id: uint64
    sequence_number: int64
    accepted: bool
    stamp: Time


@dataclass
class PickGetResultRequest(
    IdlStruct, typename="densegrasp_msgs::action::dds_::Pick_GetResult_Request_"
):
    client_id: uint64
    sequence_number: int64
    goal_id: UUID


@dataclass
class PickGetResultResponse(
    IdlStruct, typename="densegrasp_msgs::action::dds_::Pick_GetResult_Response_"
):
    client_id: uint64
    sequence_number: int64
    status: int8
    result: PickResult


@dataclass
class PickFeedbackMessage(
    IdlStruct, typename="densegrasp_msgs::action::dds_::Pick_FeedbackMessage_"
):
    goal_id: UUID
    feedback: PickFeedback


# The fields each message of ros2/densegrasp_msgs declares, in order, as the files are read
# against: the client checks these declarations against the interface files themselves.
DECLARED = {
    "action/Pick.action": [PickGoal, PickResult, PickFeedback],
    "msg/PickAttempt.msg": [PickAttempt],
    "msg/StageTimings.msg": [StageTimings],
    "msg/GoalRejection.msg": [GoalRejection],
}

# GoalStatus values (action_msgs/msg/GoalStatus) and Pick's constants used by the client.
STATUS_UNKNOWN, STATUS_SUCCEEDED, STATUS_CANCELED = 0, 4, 5
ERROR_NONE, ERROR_UNKNOWN_OBJECT, ERROR_CANCELED = 0, 1, 5
CANCEL_ERROR_NONE = 0
STAGES_OF_A_PICK = [1, 2, 3, 4, 5, 6]
