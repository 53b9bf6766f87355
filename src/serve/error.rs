//! What can go wrong setting the node up.

/// A part of the node could not be created: a participant, a topic, a service, the world
/// source.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error("creating {what}: {message}")]
    Create { what: String, message: String },
}
