"""An independent client of the pick action, as a ROS 2 node on rmw_cyclonedds_cpp would be.

Cyclone DDS from Python (PyPI `cyclonedds`), the types of ros_types.py (declared from the
interface files, checked against them here), and rmw_cyclonedds_cpp's service convention: each
request starts with a 16-byte header (client id, sequence number), and a reply is this client's
when it starts with the same header. Against `densegrasp serve` in sim mode with the shipped
config (oracle poses, the first table of seed 4) it checks, in order:

1. a goal for the tomato soup can: accepted, feedback through every stage, result SUCCEEDED
   from the get_result service; the detections of that look on ~/detections, the can among
   them at the result's pose;
2. a goal for an unknown object: rejected, the reason on <action>/rejections;
3. a goal canceled at its first feedback: the cancel service answers with it, the result is
   CANCELED;
4. the status topic lists both accepted goals with their end states;
5. get_result for a goal never sent: status UNKNOWN.

Exits 0 when all hold; prints what it saw. tests/serve_interop.rs runs it.
"""

import argparse
import dataclasses
import itertools
import math
import os
import random
import sys
import time
import uuid
from pathlib import Path

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

import ros_types as t

ROOT = Path(__file__).resolve().parents[2]
CATALOG = {
    "005_tomato_soup_can",
    "006_mustard_bottle",
    "007_tuna_fish_can",
    "011_banana",
    "021_bleach_cleanser",
}
CAMERA_FRAME = "head_rgbd_sensor_rgb_frame"
POLL = 0.005

# ROS 2's QoS: services and feedback reliable and volatile; the status topic transient local.
# Data representation XCDR1, what ROS 2 speaks.
XCDR1 = Policy.DataRepresentation(use_cdrv0_representation=True)
RELIABLE = Policy.Reliability.Reliable(max_blocking_time=duration(milliseconds=100))
VOLATILE = Qos(RELIABLE, Policy.Durability.Volatile, Policy.History.KeepLast(100), XCDR1)
LATCHED = Qos(RELIABLE, Policy.Durability.TransientLocal, Policy.History.KeepLast(1), XCDR1)


class Failed(Exception):
    pass


def check(condition, what):
    if not condition:
        raise Failed(what)
    print(f"ok: {what}", flush=True)


def declared_fields(text):
    """Field names and types of each section of a .msg/.action file, constants left out."""
    sections = [[]]
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if line == "---":
            sections.append([])
        elif line and "=" not in line:
            kind, name = line.split()[:2]
            sections[-1].append((name, kind))
    return sections


# rosidl's primitive types as ros_types declares them.
PRIMITIVES = {
    "bool": bool,
    "string": str,
    "uint8": t.uint8,
    "uint32": t.uint32,
    "float64": t.float64,
}


def check_declarations():
    for path, structs in t.DECLARED.items():
        sections = declared_fields((ROOT / "ros2/densegrasp_msgs" / path).read_text())
        for struct, fields in zip(structs, sections, strict=True):
            mine = [(f.name, f.type) for f in dataclasses.fields(struct)]
            check(
                [n for n, _ in mine] == [n for n, _ in fields],
                f"{struct.__name__} fields follow {path}",
            )
            for (name, kind), (_, declared) in zip(mine, fields, strict=True):
                if declared in PRIMITIVES and kind != PRIMITIVES[declared]:
                    raise Failed(f"{struct.__name__}.{name} is {kind}, {path} says {declared}")


class Service:
    """A service client in rmw_cyclonedds_cpp's convention."""

    def __init__(self, participant, name, request_type, response_type):
        self.requests = DataWriter(
            participant, Topic(participant, f"rq{name}Request", request_type), qos=VOLATILE
        )
        self.replies = DataReader(
            participant, Topic(participant, f"rr{name}Reply", response_type), qos=VOLATILE
        )
        self.client_id = random.getrandbits(64)
        self.sequence = itertools.count(1)
        self.name = name

    def send(self, make):
        sequence = next(self.sequence)
        self.requests.write(make(self.client_id, sequence))
        return sequence

    def reply(self, sequence, timeout, while_waiting=lambda: None):
        """The reply to `sequence`: the one whose header is this client's. Replies to other
        clients (a foreign header, or another RMW's layout that does not decode) pass by."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            while_waiting()
            try:
                samples = self.replies.take(N=1)
            except Exception:  # a reply in another convention: not ours
                continue
            for sample in samples:
                if (sample.client_id, sample.sequence_number) == (self.client_id, sequence):
                    return sample
            if not samples:
                time.sleep(POLL)
        raise Failed(f"no reply on {self.name} within {timeout} s")

    def call(self, make, timeout):
        return self.reply(self.send(make), timeout)


def new_goal_id():
    return t.UUID(uuid.uuid4().bytes)


def take_all(reader):
    out = []
    while True:
        try:
            samples = reader.take(N=64)
        except Exception:
            continue
        if not samples:
            return out
        out.extend(samples)


def close(a, b, tolerance=1e-9):
    pa, pb, qa, qb = a.position, b.position, a.orientation, b.orientation
    return all(
        math.isclose(x, y, abs_tol=tolerance)
        for x, y in [
            (pa.x, pb.x),
            (pa.y, pb.y),
            (pa.z, pb.z),
            (qa.x, qb.x),
            (qa.y, qb.y),
            (qa.z, qb.z),
            (qa.w, qb.w),
        ]
    )


class PickClient:
    def __init__(self, participant, action, detections_topic):
        base = f"{action}/_action"
        self.goals = Service(
            participant, f"{base}/send_goal", t.PickSendGoalRequest, t.PickSendGoalResponse
        )
        self.results = Service(
            participant, f"{base}/get_result", t.PickGetResultRequest, t.PickGetResultResponse
        )
        self.cancels = Service(
            participant, f"{base}/cancel_goal", t.CancelGoalRequest, t.CancelGoalResponse
        )

        def reader(name, kind, qos=VOLATILE):
            return DataReader(participant, Topic(participant, f"rt{name}", kind), qos=qos)

        self.feedback = reader(f"{base}/feedback", t.PickFeedbackMessage)
        self.status = reader(f"{base}/status", t.GoalStatusArray, LATCHED)
        self.rejections = reader(f"{action}/rejections", t.GoalRejection)
        self.detections = reader(detections_topic, t.Detection3DArray)
        self.feedback_seen = []

    def wait_for_server(self, timeout):
        """Until every endpoint has matched the server's, then a moment for the other side."""
        writers = [s.requests for s in (self.goals, self.results, self.cancels)]
        readers = [s.replies for s in (self.goals, self.results, self.cancels)]
        readers += [self.feedback, self.status, self.rejections, self.detections]
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if all(w.get_matched_subscriptions() for w in writers) and all(
                r.get_matched_publications() for r in readers
            ):
                time.sleep(0.5)
                return
            time.sleep(0.05)
        unmatched = [w.topic.name for w in writers if not w.get_matched_subscriptions()]
        unmatched += [r.topic.name for r in readers if not r.get_matched_publications()]
        raise Failed(
            f"the action server was not discovered within {timeout} s: {unmatched} unmatched"
        )

    def collect_feedback(self):
        self.feedback_seen.extend(take_all(self.feedback))

    def send_goal(self, goal, timeout):
        goal_id = new_goal_id()
        response = self.goals.call(lambda c, s: t.PickSendGoalRequest(c, s, goal_id, goal), timeout)
        return goal_id, response

    def result(self, goal_id, timeout, on_feedback=None):
        sequence = self.results.send(lambda c, s: t.PickGetResultRequest(c, s, goal_id))

        def while_waiting():
            before = len(self.feedback_seen)
            self.collect_feedback()
            if on_feedback:
                for message in self.feedback_seen[before:]:
                    if message.goal_id == goal_id:
                        on_feedback(message)

        return self.results.reply(sequence, timeout, while_waiting)

    def feedback_of(self, goal_id):
        self.collect_feedback()
        return [m.feedback for m in self.feedback_seen if m.goal_id == goal_id]

    def cancel(self, goal_id, timeout):
        info = t.GoalInfo(goal_id, t.Time(0, 0))
        return self.cancels.call(lambda c, s: t.CancelGoalRequest(c, s, info), timeout)


def pick(name):
    return t.PickGoal(object_name=name, max_attempts=1, plan_only=False, time_limit=300.0)


def run(client, timeout):
    # 1. A goal through to its result, with feedback and the look's detections.
    can, accepted = client.send_goal(pick("005_tomato_soup_can"), timeout)
    check(accepted.accepted and accepted.stamp.sec > 0, "the can's goal is accepted, stamped")
    response = client.result(can, timeout)
    result = response.result
    check(response.status == t.STATUS_SUCCEEDED, f"the can's goal SUCCEEDED ({result.message})")
    check(
        result.success and result.error_code == t.ERROR_NONE, "its result says success, ERROR_NONE"
    )
    check(result.object_name == "005_tomato_soup_can", "its result names the can")
    check(result.object_pose.header.frame_id == CAMERA_FRAME, "its pose is in the camera frame")
    time.sleep(0.2)
    stages = [f.stage for f in client.feedback_of(can)]
    check(stages == t.STAGES_OF_A_PICK, f"feedback went through every stage: {stages}")
    arrays = take_all(client.detections)
    check(len(arrays) == 1, f"one detection array for one look ({len(arrays)})")
    array = arrays[0]
    check(array.header.frame_id == CAMERA_FRAME, "detections are in the camera frame")
    ids = {d.id for d in array.detections}
    check(ids == CATALOG, f"every object on the first table is detected: {sorted(ids)}")
    found = next(d for d in array.detections if d.id == "005_tomato_soup_can")
    check(
        found.results[0].hypothesis.class_id == "005_tomato_soup_can",
        "class id is the object's name",
    )
    check(0.0 <= found.results[0].hypothesis.score <= 1.0, "score in [0, 1]")
    check(
        close(found.results[0].pose.pose, result.object_pose.pose),
        "the can is detected at the result's pose",
    )
    covariance = list(result.object_pose_covariance)
    check(
        covariance == list(found.results[0].pose.covariance),
        "the result's covariance is the detection's",
    )
    check(
        all(covariance[6 * i + i] > 0.0 for i in range(6)),
        "the covariance has a variance on every axis",
    )
    check(
        all(
            d.bbox.size.x > 0 and d.bbox.size.y > 0 and d.bbox.size.z > 0 for d in array.detections
        ),
        "every detection has a box",
    )

    # 2. An unknown object: rejected, the reason published beside the action.
    banana, response = client.send_goal(pick("banana"), timeout)
    check(not response.accepted, "a goal for `banana` is rejected")
    deadline = time.monotonic() + timeout
    rejection = None
    while rejection is None and time.monotonic() < deadline:
        rejection = next((r for r in take_all(client.rejections) if r.goal_id == banana), None)
        time.sleep(POLL)
    check(rejection is not None, "its rejection reason is published")
    check(rejection.error_code == t.ERROR_UNKNOWN_OBJECT, "with ERROR_UNKNOWN_OBJECT")
    check("011_banana" in rejection.reason, f"naming the known objects: {rejection.reason}")

    # 3. A goal canceled at its first feedback.
    bottle, response = client.send_goal(pick("006_mustard_bottle"), timeout)
    check(response.accepted, "the bottle's goal is accepted")
    canceled = []

    def cancel_once(_message):
        if not canceled:
            canceled.append(client.cancel(bottle, timeout))

    response = client.result(bottle, timeout, on_feedback=cancel_once)
    check(len(canceled) == 1, "a cancel request was answered")
    check(canceled[0].return_code == t.CANCEL_ERROR_NONE, "the cancel is accepted")
    check(
        [g.goal_id for g in canceled[0].goals_canceling] == [bottle], "it cancels the bottle's goal"
    )
    check(
        response.status == t.STATUS_CANCELED,
        f"the bottle's goal ends CANCELED ({response.result.message})",
    )
    check(response.result.error_code == t.ERROR_CANCELED, "with ERROR_CANCELED")

    # 4. The status list: both accepted goals, in order, with their end states.
    time.sleep(0.2)
    arrays = take_all(client.status)
    check(bool(arrays), "the status topic is published")
    listed = [(s.goal_info.goal_id, s.status) for s in arrays[-1].status_list]
    check(
        listed == [(can, t.STATUS_SUCCEEDED), (bottle, t.STATUS_CANCELED)],
        "the status list holds both goals",
    )

    # 5. A goal the server never saw.
    response = client.results.call(
        lambda c, s: t.PickGetResultRequest(c, s, new_goal_id()), timeout
    )
    check(
        response.status == t.STATUS_UNKNOWN and response.result.object_name == "",
        "an unknown goal's result is UNKNOWN and empty",
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--action", default="/densegrasp/pick")
    parser.add_argument("--detections", default="/densegrasp/detections")
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per wait")
    args = parser.parse_args()
    print(f"CYCLONEDDS_URI={os.environ.get('CYCLONEDDS_URI', '')}", flush=True)
    try:
        check_declarations()
        participant = DomainParticipant(args.domain)
        client = PickClient(participant, args.action, args.detections)
        client.wait_for_server(args.timeout)
        run(client, args.timeout)
    except Failed as failure:
        print(f"FAIL: {failure}", flush=True)
        return 1
    print("all checks passed", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
