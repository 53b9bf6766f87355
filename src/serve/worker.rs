//! The thread that owns the pick pipeline. Stage calls block (rendering, planning, waiting for
//! camera frames), so they run here, one at a time, while the node's async loop keeps
//! answering goals and cancel requests. One thread for the node's life: goals add none.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc;
use std::thread::JoinHandle;

use futures::channel::oneshot;

use super::pipeline::PickPipeline;

type Job = Box<dyn FnOnce(&mut dyn PickPipeline) + Send>;

pub struct PipelineWorker {
    jobs: Option<mpsc::Sender<Job>>,
    thread: Option<JoinHandle<()>>,
}

/// The worker thread is gone (it could not be started, or a stage panicked).
#[derive(Debug, thiserror::Error)]
#[error("the pipeline worker stopped: {0}")]
pub struct WorkerGone(pub String);

impl PipelineWorker {
    pub fn start(mut pipeline: Box<dyn PickPipeline>) -> std::io::Result<Self> {
        let (jobs, inbox) = mpsc::channel::<Job>();
        let thread = std::thread::Builder::new()
            .name("pick-pipeline".into())
            .spawn(move || {
                for job in inbox {
                    job(pipeline.as_mut());
                }
            })?;
        Ok(PipelineWorker {
            jobs: Some(jobs),
            thread: Some(thread),
        })
    }

    /// Runs `f` on the worker and waits (asynchronously) for its value. A panic inside `f` is
    /// caught and reported, so one bad stage does not take the node down.
    pub async fn call<T: Send + 'static>(
        &self,
        f: impl FnOnce(&mut dyn PickPipeline) -> T + Send + 'static,
    ) -> Result<T, WorkerGone> {
        let (reply, answer) = oneshot::channel();
        let job: Job = Box::new(move |pipeline| {
            let outcome = catch_unwind(AssertUnwindSafe(|| f(pipeline)));
            // The caller may have given up (time limit); then nobody wants the value.
            let _ = reply.send(outcome.map_err(|panic| panic_message(&panic)));
        });
        let jobs = self
            .jobs
            .as_ref()
            .ok_or_else(|| WorkerGone("shut down".into()))?;
        jobs.send(job)
            .map_err(|_| WorkerGone("thread exited".into()))?;
        match answer.await {
            Ok(Ok(value)) => Ok(value),
            Ok(Err(panic)) => Err(WorkerGone(format!("a stage panicked: {panic}"))),
            Err(_) => Err(WorkerGone("thread exited".into())),
        }
    }
}

fn panic_message(panic: &Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

impl Drop for PipelineWorker {
    fn drop(&mut self) {
        // Closing the channel ends the thread's loop once the current stage returns.
        self.jobs.take();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
