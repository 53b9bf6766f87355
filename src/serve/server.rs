//! The `/densegrasp/pick` action server: admits goals (accept, or reject with a published
//! reason), runs them one at a time on the pipeline worker, honours cancel requests between
//! stages, and ends every accepted goal with exactly one result.

use std::cell::{Cell, RefCell};
use std::collections::{BTreeSet, VecDeque};
use std::rc::Rc;
use std::time::Duration;

use ros2_client::action::{ActionClientQosPolicies, GoalId, GoalStatusEnum};
use ros2_client::dds::rustdds::DomainParticipant;
use ros2_client::qos::{Durability, History};
use ros2_client::{ActionTypeName, MessageTypeName, Name, Node, Publisher, QosProfile};
use smol::channel::{Receiver, Sender};
use tracing::{info, warn};

use super::action::{ActionQos, ActionServer, NewGoal};
use super::admission::{admit, validate_goal, Refusal};
use super::codes::ErrorCode;
use super::config::ServerConfig;
use super::error::ServeError;
use super::msgs::{GoalRejection, PickFeedback, PickGoal, PickResult};
use super::pipeline::PickPipeline;
use super::run::{Ending, GoalRun, GoalSpec};
use super::visuals::Visuals;
use super::worker::PipelineWorker;

/// The ROS 2 type of the action: `densegrasp_msgs/action/Pick`.
pub fn pick_action_type() -> ActionTypeName {
    ActionTypeName::new("densegrasp_msgs", "Pick")
}

/// The topic on which rejection reasons are published, next to the action.
pub fn rejections_topic(action: &str) -> String {
    format!("{}/rejections", action.trim_end_matches('/'))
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

fn server_qos() -> ActionQos {
    ActionQos {
        services: volatile_qos(),
        feedback: volatile_qos(),
        status: status_qos(),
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

pub type PickActionServer = ActionServer<PickGoal, PickResult, PickFeedback>;

struct Waiting {
    id: GoalId,
    spec: GoalSpec,
}

struct Running {
    id: GoalId,
    cancel: Rc<Cell<bool>>,
}

pub struct PickServer {
    action: PickActionServer,
    rejections: Publisher<GoalRejection>,
    visuals: Visuals,
    worker: PipelineWorker,
    objects: BTreeSet<String>,
    config: ServerConfig,
}

impl PickServer {
    /// Creates the action server (its services on `participant`, the node's) and its
    /// rejections topic on `node`, and starts the pipeline worker.
    pub fn new(
        node: &mut Node,
        participant: &DomainParticipant,
        config: &ServerConfig,
        pipeline: Box<dyn PickPipeline>,
    ) -> Result<Self, ServeError> {
        let action = ActionServer::new(
            node,
            participant,
            &config.node.action,
            &pick_action_type(),
            config.ros.service_mapping.policy(),
            &server_qos(),
            Duration::from_secs_f64(config.goals.result_timeout),
        )?;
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
        let visuals = Visuals::new(node, config, pipeline.world_from_camera())?;
        let objects = pipeline.object_names().into_iter().collect();
        let worker =
            PipelineWorker::start(pipeline).map_err(|e| create_error("the pipeline worker", e))?;
        Ok(PickServer {
            action,
            rejections,
            visuals,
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
        let intake = self.intake(&waiting, &running, &doorbell);
        let execution = self.execution(&waiting, &running, &rung);
        let cancels = self.cancels(&waiting, &running);
        info!(action = %self.config.node.action, mapping = ?self.config.ros.service_mapping, "serving pick goals");
        futures::join!(
            intake,
            execution,
            cancels,
            self.action.serve_results(),
            self.action.expire_results()
        );
    }

    async fn intake(
        &self,
        waiting: &RefCell<VecDeque<Waiting>>,
        running: &RefCell<Option<Running>>,
        doorbell: &Sender<()>,
    ) {
        loop {
            let new = match self.action.receive_goal().await {
                Ok(new) => new,
                Err(e) => {
                    warn!("receiving a goal: {e}");
                    continue;
                }
            };
            let decision = if self.action.is_known(&new.id) {
                Err(Refusal {
                    code: ErrorCode::InvalidGoal,
                    reason: format!("goal id {:?} is already in use", new.id),
                })
            } else {
                validate_goal(&new.goal, &self.config.goals, &self.objects).and_then(|spec| {
                    admit(
                        &self.config.goals,
                        running.borrow().is_some(),
                        waiting.borrow().len(),
                    )
                    .map(|()| spec)
                })
            };
            match decision {
                Ok(spec) => match self.action.accept(&new).await {
                    Ok(()) => {
                        info!(goal = ?new.id, object = %new.goal.object_name, convention = ?new.requester().convention(), "goal accepted");
                        waiting.borrow_mut().push_back(Waiting { id: new.id, spec });
                        let _ = doorbell.try_send(());
                    }
                    Err(e) => warn!("accepting a goal: {e}"),
                },
                Err(refusal) => self.reject(new, refusal).await,
            }
        }
    }

    async fn reject(&self, new: NewGoal<PickGoal>, refusal: Refusal) {
        info!(goal = ?new.id, code = ?refusal.code, reason = %refusal.reason, convention = ?new.requester().convention(), "goal rejected");
        // The reason goes out first, so a client that sees the rejection can already read it.
        let message = GoalRejection {
            goal_id: new.id,
            error_code: refusal.code as u8,
            reason: refusal.reason,
        };
        if let Err(e) = self.rejections.async_publish(message).await {
            warn!("publishing a rejection reason: {e:?}");
        }
        self.action.reject(new).await;
    }

    async fn execution(
        &self,
        waiting: &RefCell<VecDeque<Waiting>>,
        running: &RefCell<Option<Running>>,
        rung: &Receiver<()>,
    ) {
        loop {
            let next = waiting.borrow_mut().pop_front();
            let Some(Waiting { id, spec }) = next else {
                if rung.recv().await.is_err() {
                    return;
                }
                continue;
            };
            let cancel = Rc::new(Cell::new(false));
            *running.borrow_mut() = Some(Running {
                id,
                cancel: cancel.clone(),
            });
            if let Err(e) = self.action.execute(&id).await {
                warn!("starting a goal: {e}");
                running.borrow_mut().take();
                continue;
            }
            let feedback = |message: PickFeedback| self.action.publish_feedback(id, message);
            let run = GoalRun::new(
                &self.worker,
                &self.visuals,
                &spec,
                &self.config.frames.camera,
                &cancel,
                feedback,
            );
            let (ending, result) = run.run().await;
            info!(goal = ?id, ?ending, code = result.error_code, message = %result.message, "goal ended");
            running.borrow_mut().take();
            self.end(&id, ending, result).await;
        }
    }

    async fn end(&self, id: &GoalId, ending: Ending, result: PickResult) {
        let status = match ending {
            Ending::Succeeded => GoalStatusEnum::Succeeded,
            Ending::Aborted => GoalStatusEnum::Aborted,
            Ending::Canceled => GoalStatusEnum::Canceled,
        };
        if let Err(e) = self.action.finish(id, status, result).await {
            warn!("ending a goal: {e}");
        }
    }

    async fn cancels(
        &self,
        waiting: &RefCell<VecDeque<Waiting>>,
        running: &RefCell<Option<Running>>,
    ) {
        loop {
            let request = match self.action.receive_cancel().await {
                Ok(request) => request,
                Err(e) => {
                    warn!("receiving a cancel request: {e}");
                    continue;
                }
            };
            let canceling: BTreeSet<GoalId> = request.canceling.iter().map(|g| g.goal_id).collect();
            if let Some(run) = running.borrow().as_ref() {
                if canceling.contains(&run.id) {
                    run.cancel.set(true);
                }
            }
            let dequeued: Vec<GoalId> = {
                let mut queue = waiting.borrow_mut();
                let before: Vec<GoalId> = queue.iter().map(|w| w.id).collect();
                queue.retain(|w| !canceling.contains(&w.id));
                before
                    .into_iter()
                    .filter(|id| canceling.contains(id))
                    .collect()
            };
            info!(code = ?request.code, goals = canceling.len(), "cancel request");
            self.action.answer_cancel(request).await;
            // A waiting goal has no stage to finish: it ends now.
            for id in dequeued {
                self.end(&id, Ending::Canceled, canceled_while_waiting())
                    .await;
            }
        }
    }
}

fn canceled_while_waiting() -> PickResult {
    PickResult {
        error_code: ErrorCode::Canceled as u8,
        message: "canceled while waiting in the queue".into(),
        ..PickResult::default()
    }
}
