//! The `/densegrasp/pick` action server: admits goals (accept, or reject with a published
//! reason), runs them one at a time on the pipeline worker, honours cancel requests between
//! stages, and delivers exactly one result per accepted goal.

use std::cell::{Cell, RefCell};
use std::collections::{BTreeSet, VecDeque};
use std::rc::Rc;
use std::time::Duration;

use futures::FutureExt;
use ros2_client::action::{
    AcceptedGoalHandle, ActionClientQosPolicies, ActionServerQosPolicies, AsyncActionServer,
    ExecutingGoalHandle, GoalEndStatus, GoalId,
};
use ros2_client::qos::{Durability, History};
use ros2_client::{ActionTypeName, MessageTypeName, Name, Node, Publisher, QosProfile};
use smol::channel::{Receiver, Sender};
use tracing::{debug, info, warn};

use super::admission::{admit, validate_goal, Refusal};
use super::codes::ErrorCode;
use super::config::ServerConfig;
use super::msgs::{GoalRejection, PickFeedback, PickGoal, PickResult, PoseStamped, StageTimings};
use super::pipeline::PickPipeline;
use super::run::{Ending, GoalRun, GoalSpec};
use super::worker::PipelineWorker;

/// The ROS 2 type of the action: `densegrasp_msgs/action/Pick`.
pub fn pick_action_type() -> ActionTypeName {
    ActionTypeName::new("densegrasp_msgs", "Pick")
}

/// The topic on which rejection reasons are published, next to the action.
pub fn rejections_topic(action: &str) -> String {
    format!("{}/rejections", action.trim_end_matches('/'))
}

#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error("creating {what}: {message}")]
    Create { what: String, message: String },
}

fn create_error(what: impl Into<String>, e: impl std::fmt::Debug) -> ServeError {
    ServeError::Create {
        what: what.into(),
        message: format!("{e:?}"),
    }
}

/// Reliable, volatile, a few deep: ROS 2's defaults for services and feedback.
fn volatile_qos() -> QosProfile {
    QosProfile::publisher_default()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 16 })
}

/// ROS 2 action clients ask for a transient-local status topic.
fn status_qos() -> QosProfile {
    QosProfile::publisher_default()
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 })
}

pub fn server_qos() -> ActionServerQosPolicies {
    ActionServerQosPolicies {
        goal_service: volatile_qos(),
        result_service: volatile_qos(),
        cancel_service: volatile_qos(),
        feedback_publisher: volatile_qos(),
        status_publisher: status_qos(),
    }
}

/// The QoS a client of this server should use (tests, tools).
pub fn client_qos() -> ActionClientQosPolicies {
    ActionClientQosPolicies {
        goal_service: volatile_qos(),
        result_service: volatile_qos(),
        cancel_service: volatile_qos(),
        feedback_subscription: volatile_qos(),
        status_subscription: status_qos(),
    }
}

/// The QoS of the rejections topic.
pub fn rejections_qos() -> QosProfile {
    volatile_qos()
}

pub type PickActionServer = AsyncActionServer<PickGoal, PickResult, PickFeedback>;

struct Waiting {
    handle: AcceptedGoalHandle<PickGoal>,
    spec: GoalSpec,
}

struct Running {
    id: GoalId,
    cancel: Rc<Cell<bool>>,
}

type Finished = (ExecutingGoalHandle<PickGoal>, Ending, PickResult);

pub struct PickServer {
    action: PickActionServer,
    rejections: Publisher<GoalRejection>,
    worker: PipelineWorker,
    objects: BTreeSet<String>,
    config: ServerConfig,
}

impl PickServer {
    /// Creates the action server and its rejections topic on `node`, and starts the pipeline
    /// worker.
    pub fn new(
        node: &mut Node,
        config: &ServerConfig,
        pipeline: Box<dyn PickPipeline>,
    ) -> Result<Self, ServeError> {
        let action_name = Name::parse(&config.node.action)
            .map_err(|e| create_error(format!("action name `{}`", config.node.action), e))?;
        let action = node
            .create_action_server(
                config.ros.service_mapping.into(),
                &action_name,
                &pick_action_type(),
                server_qos(),
            )
            .map_err(|e| create_error("the action server", e))?;
        let topic_name = rejections_topic(&config.node.action);
        let topic = node
            .create_topic(
                &Name::parse(&topic_name).map_err(|e| create_error(&topic_name, e))?,
                MessageTypeName::new("densegrasp_msgs", "GoalRejection"),
                &rejections_qos(),
            )
            .map_err(|e| create_error(&topic_name, e))?;
        let rejections = node
            .create_publisher(&topic, None)
            .map_err(|e| create_error(&topic_name, e))?;
        let objects = pipeline.object_names().into_iter().collect();
        let worker =
            PipelineWorker::start(pipeline).map_err(|e| create_error("the pipeline worker", e))?;
        Ok(PickServer {
            action: AsyncActionServer::new(action),
            rejections,
            worker,
            objects,
            config: config.clone(),
        })
    }

    /// Serves goals until the future is dropped.
    pub async fn serve(&self) {
        let waiting = RefCell::new(VecDeque::new());
        let running = RefCell::new(None);
        let (doorbell, rung) = smol::channel::unbounded();
        let (finished, to_deliver) = smol::channel::unbounded();
        let intake = self.intake(&waiting, &running, &doorbell);
        let execution = self.execution(&waiting, &running, &rung, &finished);
        let cancels = self.cancels(&waiting, &running, &finished);
        let delivery = self.delivery(&to_deliver);
        info!(action = %self.config.node.action, "serving pick goals");
        futures::join!(intake, execution, cancels, delivery);
    }

    async fn intake(
        &self,
        waiting: &RefCell<VecDeque<Waiting>>,
        running: &RefCell<Option<Running>>,
        doorbell: &Sender<()>,
    ) {
        loop {
            let handle = match self.action.receive_new_goal().await {
                Ok(handle) => handle,
                Err(e) => {
                    warn!("receiving a goal: {e:?}");
                    continue;
                }
            };
            let Some(goal) = self.action.get_new_goal(handle.clone()) else {
                continue;
            };
            let decision =
                validate_goal(&goal, &self.config.goals, &self.objects).and_then(|spec| {
                    admit(
                        &self.config.goals,
                        running.borrow().is_some(),
                        waiting.borrow().len(),
                    )
                    .map(|()| spec)
                });
            match decision {
                Ok(spec) => match self.action.accept_goal(handle).await {
                    Ok(handle) => {
                        info!(goal = ?handle.goal_id(), object = %goal.object_name, "goal accepted");
                        waiting.borrow_mut().push_back(Waiting { handle, spec });
                        let _ = doorbell.try_send(());
                    }
                    Err(e) => warn!("accepting a goal: {e:?}"),
                },
                Err(refusal) => self.reject(handle, refusal).await,
            }
        }
    }

    async fn reject(&self, handle: ros2_client::action::NewGoalHandle<PickGoal>, refusal: Refusal) {
        let goal_id = handle.goal_id();
        info!(goal = ?goal_id, code = ?refusal.code, reason = %refusal.reason, "goal rejected");
        // The reason goes out first, so a client that sees the rejection can already read it.
        let message = GoalRejection {
            goal_id,
            error_code: refusal.code as u8,
            reason: refusal.reason,
        };
        if let Err(e) = self.rejections.async_publish(message).await {
            warn!("publishing a rejection reason: {e:?}");
        }
        if let Err(e) = self.action.reject_goal(handle).await {
            warn!("rejecting a goal: {e:?}");
        }
    }

    async fn execution(
        &self,
        waiting: &RefCell<VecDeque<Waiting>>,
        running: &RefCell<Option<Running>>,
        rung: &Receiver<()>,
        finished: &Sender<Finished>,
    ) {
        loop {
            let next = waiting.borrow_mut().pop_front();
            let Some(Waiting { handle, spec }) = next else {
                if rung.recv().await.is_err() {
                    return;
                }
                continue;
            };
            let cancel = Rc::new(Cell::new(false));
            *running.borrow_mut() = Some(Running {
                id: handle.goal_id(),
                cancel: cancel.clone(),
            });
            let executing = match self.action.start_executing_goal(handle).await {
                Ok(executing) => executing,
                Err(e) => {
                    warn!("starting a goal: {e:?}");
                    running.borrow_mut().take();
                    continue;
                }
            };
            let feedback = |message: PickFeedback| {
                let handle = executing.clone();
                async move {
                    // Fails only once a cancel has moved the goal to CANCELING; the stage that
                    // is running then ends the goal anyway.
                    if let Err(e) = self.action.publish_feedback(handle, message).await {
                        debug!("feedback not published: {e:?}");
                    }
                }
            };
            let run = GoalRun::new(
                &self.worker,
                &spec,
                &self.config.frames.camera,
                &cancel,
                feedback,
            );
            let (ending, result) = run.run().await;
            info!(goal = ?executing.goal_id(), ?ending, code = result.error_code, message = %result.message, "goal ended");
            running.borrow_mut().take();
            if finished.send((executing, ending, result)).await.is_err() {
                return;
            }
        }
    }

    async fn cancels(
        &self,
        waiting: &RefCell<VecDeque<Waiting>>,
        running: &RefCell<Option<Running>>,
        finished: &Sender<Finished>,
    ) {
        loop {
            let request = match self.action.receive_cancel_request().await {
                Ok(request) => request,
                Err(e) => {
                    warn!("receiving a cancel request: {e:?}");
                    continue;
                }
            };
            let mut canceling = Vec::new();
            if let Some(run) = running.borrow().as_ref() {
                if request.contains_goal(&run.id) {
                    run.cancel.set(true);
                    canceling.push(run.id);
                }
            }
            let dequeued: Vec<Waiting> = {
                let mut queue = waiting.borrow_mut();
                let (hit, keep): (Vec<Waiting>, Vec<Waiting>) = queue
                    .drain(..)
                    .partition(|w| request.contains_goal(&w.handle.goal_id()));
                *queue = keep.into();
                hit
            };
            // A result can only be sent for an executing goal, so a waiting goal is moved to
            // executing before it is canceled.
            let mut ended = Vec::new();
            for w in dequeued {
                match self.action.start_executing_goal(w.handle).await {
                    Ok(executing) => {
                        canceling.push(executing.goal_id());
                        ended.push(executing);
                    }
                    Err(e) => warn!("canceling a waiting goal: {e:?}"),
                }
            }
            if let Err(e) = self
                .action
                .respond_to_cancel_requests(&request, canceling.into_iter())
                .await
            {
                warn!("answering a cancel request: {e:?}");
            }
            for executing in ended {
                let result = canceled_while_waiting();
                if finished
                    .send((executing, Ending::Canceled, result))
                    .await
                    .is_err()
                {
                    return;
                }
            }
        }
    }

    /// Sends results one at a time: the action server reads result requests in one stream.
    async fn delivery(&self, to_deliver: &Receiver<Finished>) {
        let wait = Duration::from_secs_f64(self.config.goals.result_wait);
        while let Ok((executing, ending, result)) = to_deliver.recv().await {
            let goal = executing.goal_id();
            let status = match ending {
                Ending::Succeeded => GoalEndStatus::Succeeded,
                Ending::Aborted => GoalEndStatus::Aborted,
                Ending::Canceled => GoalEndStatus::Canceled,
            };
            let sent = futures::select! {
                sent = self.action.send_result_response(executing, status, result).fuse() => Some(sent),
                _ = FutureExt::fuse(smol::Timer::after(wait)) => None,
            };
            match sent {
                Some(Ok(())) => debug!(?goal, "result delivered"),
                Some(Err(e)) => warn!(?goal, "sending a result: {e:?}"),
                None => warn!(?goal, "no client asked for the result within {wait:?}"),
            }
        }
    }
}

fn canceled_while_waiting() -> PickResult {
    PickResult {
        success: false,
        error_code: ErrorCode::Canceled as u8,
        message: "canceled while waiting in the queue".into(),
        object_name: String::new(),
        object_pose: PoseStamped::none(),
        grasp_pose: PoseStamped::none(),
        attempts: Vec::new(),
        timings: StageTimings::default(),
    }
}
