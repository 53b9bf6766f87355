//! A ROS 2 action server: its three services through [`crate::serve::rpc`] (each request
//! answered in its RMW's convention), feedback and the goal status list on ros2-client topics,
//! and the goals in a [`GoalTable`].

use std::cell::RefCell;
use std::time::{Duration, Instant};

use ros2_client::action::{
    FeedbackMessage, GetResultRequest, GetResultResponse, GoalId, GoalInfo, GoalStatusEnum,
    SendGoalRequest, SendGoalResponse,
};
use ros2_client::action_msgs::{CancelGoalResponse, CancelGoalResponseEnum, GoalStatusArray};
use ros2_client::builtin_interfaces::Time;
use ros2_client::dds::rustdds::no_key::DataWriterCdr;
use ros2_client::dds::rustdds::{DomainParticipant, QosPolicies, Timestamp, TopicKind};
use ros2_client::{ActionTypeName, Message, MessageTypeName, Name, Node, Publisher, QosProfile};
use serde::de::DeserializeOwned;
use serde::Serialize;
use tracing::{debug, warn};

use super::goals::{GoalError, GoalTable, ResultAnswer};
use crate::serve::error::ServeError;
use crate::serve::msgs::CancelGoalRequest;
use crate::serve::rpc::{Policy, Requester, ServiceError, ServiceNames, ServiceServer};

/// The QoS of an action's parts.
pub struct ActionQos {
    pub services: QosProfile,
    pub feedback: QosProfile,
    pub status: QosProfile,
}

/// A goal request, to be accepted or rejected.
pub struct NewGoal<G> {
    pub id: GoalId,
    pub goal: G,
    requester: Requester,
}

impl<G> NewGoal<G> {
    pub fn requester(&self) -> &Requester {
        &self.requester
    }
}

/// A cancel request, its goals already CANCELING, to be answered.
pub struct CancelRequest {
    requester: Requester,
    pub code: CancelGoalResponseEnum,
    pub canceling: Vec<GoalInfo>,
}

/// The names ROS 2 gives an action's service on DDS, e.g. for `/ns/pick`, `send_goal` and
/// `Pick_SendGoal`: `rq/ns/pick/_action/send_goalRequest` carrying
/// `pkg::action::dds_::Pick_SendGoal_Request_`.
fn service_names(
    action: &str,
    service: &str,
    package: &str,
    kind: &str,
    type_name: &str,
) -> ServiceNames {
    let base = format!("{}/_action/{service}", action.trim_start_matches('/'));
    let prefix = format!("{package}::{kind}::dds_::{type_name}");
    ServiceNames {
        request_topic: format!("rq/{base}Request"),
        reply_topic: format!("rr/{base}Reply"),
        request_type: format!("{prefix}_Request_"),
        reply_type: format!("{prefix}_Response_"),
    }
}

/// The feedback topic's DDS name and type, e.g. `rt/ns/pick/_action/feedback` carrying
/// `pkg::action::dds_::Pick_FeedbackMessage_` (ros2-client's public topic names can only say
/// `msg`, which Cyclone DDS, matching on type names, would not match).
fn feedback_names(action: &str, package: &str, type_name: &str) -> (String, String) {
    (
        format!("rt/{}/_action/feedback", action.trim_start_matches('/')),
        format!("{package}::action::dds_::{type_name}_FeedbackMessage_"),
    )
}

pub struct ActionServer<G, R, F: Serialize> {
    goals: ServiceServer<SendGoalRequest<G>, SendGoalResponse>,
    cancels: ServiceServer<CancelGoalRequest, CancelGoalResponse>,
    results: ServiceServer<GetResultRequest, GetResultResponse<R>>,
    feedback: DataWriterCdr<FeedbackMessage<F>>,
    status: Publisher<GoalStatusArray>,
    table: RefCell<GoalTable<R, Requester>>,
    result_timeout: Duration,
}

impl<G, R, F> ActionServer<G, R, F>
where
    G: Message + DeserializeOwned,
    R: Message + Serialize + DeserializeOwned + Clone + Default,
    F: Message + Serialize,
{
    /// The action `name` (fully qualified) of `action_type`: services on `participant` (the
    /// node's), topics on `node`.
    pub fn new(
        node: &mut Node,
        participant: &DomainParticipant,
        name: &str,
        action_type: &ActionTypeName,
        policy: Policy,
        qos: &ActionQos,
        result_timeout: Duration,
    ) -> Result<Self, ServeError> {
        let service_error = |e: ServiceError| ServeError::Create {
            what: format!("action `{name}`"),
            message: e.to_string(),
        };
        let (package, action) = (action_type.package_name(), action_type.type_name());
        let services = QosPolicies::from(&qos.services);
        let service = |service: &str, kind: &str, type_name: &str| {
            service_names(name, service, package, kind, type_name)
        };
        let goals = ServiceServer::new(
            participant,
            &service("send_goal", "action", &format!("{action}_SendGoal")),
            &services,
            policy,
        )
        .map_err(service_error)?;
        let results = ServiceServer::new(
            participant,
            &service("get_result", "action", &format!("{action}_GetResult")),
            &services,
            policy,
        )
        .map_err(service_error)?;
        let cancels = ServiceServer::new(
            participant,
            &service_names(name, "cancel_goal", "action_msgs", "srv", "CancelGoal"),
            &services,
            policy,
        )
        .map_err(service_error)?;
        let create = |what: &str, e: &dyn std::fmt::Debug| ServeError::Create {
            what: format!("{name} {what}"),
            message: format!("{e:?}"),
        };
        let (feedback_topic, feedback_type) = feedback_names(name, package, action);
        let feedback_qos = QosPolicies::from(&qos.feedback);
        let feedback = participant
            .create_topic(
                feedback_topic,
                feedback_type,
                &feedback_qos,
                TopicKind::NoKey,
            )
            .and_then(|topic| {
                participant
                    .create_publisher(&feedback_qos)?
                    .create_datawriter_no_key_cdr(&topic, Some(feedback_qos.clone()))
            })
            .map_err(|e| create("feedback", &e))?;
        let status_name = format!("{name}/_action/status");
        let status_topic = Name::parse(&status_name)
            .map_err(|e| create("status", &e))
            .and_then(|parsed| {
                node.create_topic(
                    &parsed,
                    MessageTypeName::new("action_msgs", "GoalStatusArray"),
                    &qos.status,
                )
                .map_err(|e| create("status", &e))
            })?;
        let status = node
            .create_publisher(&status_topic, Some(qos.status.clone()))
            .map_err(|e| create("status", &e))?;
        Ok(ActionServer {
            goals,
            cancels,
            results,
            feedback,
            status,
            table: RefCell::new(GoalTable::default()),
            result_timeout,
        })
    }

    pub async fn receive_goal(&self) -> Result<NewGoal<G>, ServiceError> {
        let (requester, request) = self.goals.receive().await?;
        Ok(NewGoal {
            id: request.goal_id,
            goal: request.goal,
            requester,
        })
    }

    /// Whether `id` is a goal this server still knows (running, or its result kept).
    pub fn is_known(&self, id: &GoalId) -> bool {
        self.table.borrow().contains(id)
    }

    pub async fn accept(&self, goal: &NewGoal<G>) -> Result<(), GoalError> {
        let stamp = Time::now();
        self.table.borrow_mut().accept(goal.id, stamp)?;
        self.answer_goal(goal, true, stamp).await;
        self.publish_status().await;
        Ok(())
    }

    pub async fn reject(&self, goal: NewGoal<G>) {
        self.answer_goal(&goal, false, Time::now()).await;
    }

    async fn answer_goal(&self, goal: &NewGoal<G>, accepted: bool, stamp: Time) {
        let response = SendGoalResponse { accepted, stamp };
        if let Err(e) = self.goals.reply(&goal.requester, &response).await {
            warn!(goal = ?goal.id, "{e}");
        }
    }

    /// ACCEPTED → EXECUTING.
    pub async fn execute(&self, id: &GoalId) -> Result<(), GoalError> {
        self.table.borrow_mut().execute(id)?;
        self.publish_status().await;
        Ok(())
    }

    pub async fn publish_feedback(&self, id: GoalId, feedback: F) {
        let message = FeedbackMessage {
            goal_id: id,
            feedback,
        };
        if let Err(e) = self
            .feedback
            .async_write(message, Some(Timestamp::now()))
            .await
        {
            debug!(goal = ?id, "feedback not published: {}", e);
        }
    }

    /// Ends a goal: its result goes to every request that waited for it, and stays for later
    /// ones until the result timeout.
    pub async fn finish(
        &self,
        id: &GoalId,
        status: GoalStatusEnum,
        result: R,
    ) -> Result<(), GoalError> {
        let waiting = self
            .table
            .borrow_mut()
            .finish(id, status, result.clone(), Instant::now())?;
        let response = GetResultResponse { status, result };
        for requester in waiting {
            if let Err(e) = self.results.reply(&requester, &response).await {
                warn!(goal = ?id, "{e}");
            }
        }
        self.publish_status().await;
        Ok(())
    }

    /// The next cancel request; the goals it cancels are CANCELING once it returns.
    pub async fn receive_cancel(&self) -> Result<CancelRequest, ServiceError> {
        let (requester, request) = self.cancels.receive().await?;
        let (code, canceling) = self.table.borrow_mut().cancel(&request.goal_info);
        Ok(CancelRequest {
            requester,
            code,
            canceling,
        })
    }

    pub async fn answer_cancel(&self, cancel: CancelRequest) {
        let changed = !cancel.canceling.is_empty();
        let response = CancelGoalResponse {
            return_code: cancel.code,
            goals_canceling: cancel.canceling,
        };
        if let Err(e) = self.cancels.reply(&cancel.requester, &response).await {
            warn!("{e}");
        }
        if changed {
            self.publish_status().await;
        }
    }

    /// Answers result requests for as long as it runs: at once for an ended goal, UNKNOWN with
    /// an empty result for one never seen or expired, at the goal's end otherwise.
    pub async fn serve_results(&self) {
        loop {
            let (requester, request) = match self.results.receive().await {
                Ok(request) => request,
                Err(e) => {
                    warn!("{e}");
                    continue;
                }
            };
            let answer = self
                .table
                .borrow_mut()
                .result_for(&request.goal_id, requester);
            let response = match answer {
                ResultAnswer::Parked => continue,
                ResultAnswer::Ready(status, result) => GetResultResponse { status, result },
                ResultAnswer::Unknown => GetResultResponse {
                    status: GoalStatusEnum::Unknown,
                    result: R::default(),
                },
            };
            if let Err(e) = self.results.reply(&requester, &response).await {
                warn!(goal = ?request.goal_id, "{e}");
            }
        }
    }

    /// Forgets ended goals once their results are older than the result timeout.
    pub async fn expire_results(&self) {
        let period =
            (self.result_timeout / 10).clamp(Duration::from_millis(10), Duration::from_secs(1));
        loop {
            smol::Timer::after(period).await;
            let expired = self
                .table
                .borrow_mut()
                .expire(Instant::now(), self.result_timeout);
            if expired > 0 {
                debug!(expired, "results expired");
                self.publish_status().await;
            }
        }
    }

    async fn publish_status(&self) {
        let status_list = self.table.borrow().status_list();
        if let Err(e) = self
            .status
            .async_publish(GoalStatusArray { status_list })
            .await
        {
            warn!("publishing the goal status: {e:?}");
        }
    }
}
