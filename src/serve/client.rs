//! A Rust client of the pick action (what the tests use; also an example for Rust callers):
//! sends a goal, reads the rejection reason or follows feedback to the result, cancels.

use std::time::Duration;

use futures::{FutureExt, StreamExt};
use ros2_client::action::{ActionClient, GoalId, GoalStatusEnum};
use ros2_client::action_msgs::GoalStatus;
use ros2_client::{MessageTypeName, Name, Node, ReadResult, ServiceMapping, Subscription};
use tracing::debug;

use super::error::ServeError;
use super::msgs::{GoalRejection, PickFeedback, PickGoal, PickResult};
use super::node::until_matched;
use super::server::{client_qos, pick_action_type, rejections_qos, rejections_topic};

#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    #[error("{what}: {message}")]
    Call { what: &'static str, message: String },
    #[error("no {what} within {wait:?}")]
    Timeout { what: &'static str, wait: Duration },
}

fn call_error(what: &'static str, e: impl std::fmt::Debug) -> ClientError {
    ClientError::Call {
        what,
        message: format!("{e:?}"),
    }
}

async fn within<T>(
    wait: Duration,
    what: &'static str,
    work: impl std::future::Future<Output = Result<T, ClientError>>,
) -> Result<T, ClientError> {
    futures::select! {
        value = work.fuse() => value,
        _ = FutureExt::fuse(smol::Timer::after(wait)) => Err(ClientError::Timeout { what, wait }),
    }
}

/// How often a reply is looked for.
const REPLY_POLL: Duration = Duration::from_millis(1);

/// The next reply `take` finds. Replies to clients of other RMW conventions come on the same
/// topic, and ros2-client's client fails on the first one it cannot decode instead of passing
/// it by; polling takes one sample at a time and skips those.
async fn reply<T>(mut take: impl FnMut() -> ReadResult<Option<T>>) -> T {
    loop {
        match take() {
            Ok(Some(reply)) => return reply,
            Ok(None) => {
                smol::Timer::after(REPLY_POLL).await;
            }
            Err(e) => debug!("skipped a reply this client cannot read: {e:?}"),
        }
    }
}

/// Time for the server to match us after we matched it.
const DISCOVERY_SETTLE: Duration = Duration::from_millis(300);

/// How a goal went, from the client's side.
#[derive(Clone, Debug, PartialEq)]
pub enum PickOutcome {
    Rejected(GoalRejection),
    Finished {
        goal_id: GoalId,
        status: GoalStatusEnum,
        result: Box<PickResult>,
        /// Every feedback message of the goal, in arrival order.
        feedback: Vec<PickFeedback>,
    },
}

/// Follows one goal at a time: ros2-client reads service replies and feedback of one action
/// client from one stream and drops those of other goals, so two goals in flight on one client
/// would lose each other's results. `pick` takes `&mut self` to rule that out; run concurrent
/// goals from separate clients.
pub struct PickClient {
    action: ActionClient<PickGoal, PickResult, PickFeedback>,
    rejections: Subscription<GoalRejection>,
}

impl PickClient {
    pub fn new(node: &mut Node, action: &str, mapping: ServiceMapping) -> Result<Self, ServeError> {
        let create = |what: &str, e: &dyn std::fmt::Debug| ServeError::Create {
            what: what.to_owned(),
            message: format!("{e:?}"),
        };
        let name = Name::parse(action).map_err(|e| create(action, &e))?;
        let action_client = node
            .create_action_client(mapping, &name, &pick_action_type(), client_qos())
            .map_err(|e| create("the action client", &e))?;
        let topic_name = rejections_topic(action);
        let topic = node
            .create_topic(
                &Name::parse(&topic_name).map_err(|e| create(&topic_name, &e))?,
                MessageTypeName::new("densegrasp_msgs", "GoalRejection"),
                &rejections_qos(),
            )
            .map_err(|e| create(&topic_name, &e))?;
        let rejections = node
            .create_subscription(&topic, None)
            .map_err(|e| create(&topic_name, &e))?;
        Ok(PickClient {
            action: action_client,
            rejections,
        })
    }

    /// Waits until this side has matched the server's services and topics (the node's spinner
    /// must run), then a moment more: discovery is not symmetric, and a reply the server sends
    /// before it has matched our reader is lost.
    pub async fn wait_for_server(&self, node: &Node, wait: Duration) -> Result<(), ClientError> {
        within(wait, "action server", async {
            until_matched(|| async {
                futures::join!(
                    self.action.goal_client().wait_for_service(node),
                    self.action.cancel_client().wait_for_service(node),
                    self.action.result_client().wait_for_service(node),
                    self.action.feedback_subscription().wait_for_publisher(node),
                    self.rejections.wait_for_publisher(node),
                );
            })
            .await;
            Ok(())
        })
        .await?;
        smol::Timer::after(DISCOVERY_SETTLE).await;
        Ok(())
    }

    /// Sends a goal and returns its id and whether it was accepted, without following it.
    pub async fn send(
        &mut self,
        goal: PickGoal,
        wait: Duration,
    ) -> Result<(GoalId, bool), ClientError> {
        let (request, goal_id) = self
            .action
            .send_goal(goal)
            .map_err(|e| call_error("sending the goal", e))?;
        let response = within(wait, "goal response", async {
            Ok(reply(|| self.action.receive_goal_response(request)).await)
        })
        .await?;
        Ok((goal_id, response.accepted))
    }

    /// Sends a goal and follows it to its end. `cancel_when` is asked at every feedback; the
    /// first time it says yes, a cancel request for the goal is sent.
    pub async fn pick(
        &mut self,
        goal: PickGoal,
        wait: Duration,
        mut cancel_when: impl FnMut(&PickFeedback) -> bool,
    ) -> Result<PickOutcome, ClientError> {
        let (goal_id, accepted) = self.send(goal, wait).await?;
        if !accepted {
            return within(wait, "rejection reason", self.rejection(goal_id))
                .await
                .map(PickOutcome::Rejected);
        }
        let mut feedback = Vec::new();
        let mut canceled = false;
        let result = within(wait, "result", async {
            let stream = self.action.feedback_stream(goal_id);
            futures::pin_mut!(stream);
            let request = self
                .action
                .request_result(goal_id)
                .map_err(|e| call_error("requesting the result", e))?;
            let result = reply(|| self.action.receive_result(request)).fuse();
            futures::pin_mut!(result);
            loop {
                futures::select! {
                    result = result => break Ok(result),
                    message = stream.select_next_some() => {
                        let Ok(message) = message else { continue };
                        if !canceled && cancel_when(&message) {
                            canceled = true;
                            self.action.cancel_goal(goal_id).map_err(|e| call_error("canceling", e))?;
                        }
                        feedback.push(message);
                    }
                }
            }
        })
        .await?;
        // Feedback and result travel on different topics; collect any feedback still queued.
        while let Ok(Some(message)) = self.action.receive_feedback(goal_id) {
            feedback.push(message);
        }
        let (status, result) = result;
        Ok(PickOutcome::Finished {
            goal_id,
            status,
            result: Box::new(result),
            feedback,
        })
    }

    async fn rejection(&self, goal_id: GoalId) -> Result<GoalRejection, ClientError> {
        let stream = self.rejections.async_stream();
        futures::pin_mut!(stream);
        loop {
            match stream.next().await {
                Some(Ok((rejection, _))) if rejection.goal_id == goal_id => return Ok(rejection),
                Some(_) => continue,
                None => return Err(call_error("reading rejections", "stream ended")),
            }
        }
    }
}

impl PickClient {
    /// Asks for the result of any goal, as a late or second client would.
    pub async fn result_of(
        &self,
        goal_id: GoalId,
        wait: Duration,
    ) -> Result<(GoalStatusEnum, PickResult), ClientError> {
        let request = self
            .action
            .request_result(goal_id)
            .map_err(|e| call_error("requesting the result", e))?;
        within(wait, "result", async {
            Ok(reply(|| self.action.receive_result(request)).await)
        })
        .await
    }

    /// Waits for a goal status list that `done` accepts (the topic keeps only the newest list).
    pub async fn status_when(
        &self,
        wait: Duration,
        done: impl Fn(&[GoalStatus]) -> bool,
    ) -> Result<Vec<GoalStatus>, ClientError> {
        within(wait, "goal status list", async {
            let stream = self.action.all_statuses_stream();
            futures::pin_mut!(stream);
            loop {
                match stream.next().await {
                    Some(Ok(array)) if done(&array.status_list) => return Ok(array.status_list),
                    Some(_) => continue,
                    None => return Err(call_error("reading goal statuses", "stream ended")),
                }
            }
        })
        .await
    }

    /// Drains result responses no request is waiting for; more than one result per goal would
    /// show up here.
    pub fn unclaimed_results(&self) -> usize {
        let mut count = 0;
        while let Ok(Some(_)) = self.action.result_client().receive_response() {
            count += 1;
        }
        count
    }
}
